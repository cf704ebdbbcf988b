#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rig::common {

// A test method: a named, versioned, immutable protocol (paper §2.3). The daemon runs it
// on the stand; the DEM twin replays the same object (see motion.hpp).
// Every default below is documented with where it comes from.
struct TestMethod {
  std::string name;                        // e.g. "paper-500"
  int version = 1;                         // bumped whenever any field changes
  std::string description;

  bool zero_indicator = true;              // zero (ddMZ) with the cone clear of the soil
  double approach_speed_mm_min = 20.0;     // not in the paper: at 20 mm/min and >= 10 frames/s contact is caught within 0.04 mm
  double contact_threshold_n = 0.5;        // ~2.5 indicator steps (0.196 N) above zero: a touch, not noise
  double max_approach_mm = 60.0;           // give up if no contact within this travel (stand has ~ container + clearance)
  // The approach's first part, optional: this much travel at fast_approach_speed_mm_min, then
  // the rest at approach_speed_mm_min. Set it to the start height minus a margin above the
  // expected surface: a contact during the fast part still counts and the force limit is
  // watched throughout. Default 0: off, the whole approach at approach_speed_mm_min.
  double fast_approach_mm = 0.0;
  double fast_approach_speed_mm_min = 100.0;  // the return speed's default: the crosshead already moves so, clear of the soil
  double penetration_depth_mm = 30.0;      // paper §2.3: 30 mm
  double penetration_speed_mm_min = 500.0; // paper §2.3: 50, 250 or 500 mm/min
  double hold_s = 0.0;                     // paper: none
  double extraction_speed_mm_min = 5.0;    // paper §2.3: 5 mm/min for every test
  double baseline_band_n = 0.2;            // |F| within one indicator step of zero = "at baseline"
  double extraction_overtravel_mm = 5.0;   // max extra travel above contact while waiting for baseline
  double return_speed_mm_min = 100.0;      // crosshead back up (not specified in the paper)
  double return_height_mm = 10.0;          // park height above the contact point
  double force_limit_n = 882.6;            // 90 % of the 981 N (100 kgf) capacity, paper Table 2
  double min_samples_per_mm = 5.0;         // one force sample per 0.2 mm of penetration at least

  // Force samples per second needed to resolve the penetration at min_samples_per_mm.
  double required_sample_rate_hz() const;
  // Durations of the kinematic stages (from the contact point), in s.
  double penetration_duration_s() const;
  double extraction_duration_s() const;
};

// The instruments' limits every method must fit (checked by validate()).
// Mark-10 ESM303 PC-control command set: the speed command `e` takes 0.5..1100 mm/min
// (daq/README.md, "Wire formats").
inline constexpr double kStandMinSpeed_mm_min = 0.5;
inline constexpr double kStandMaxSpeed_mm_min = 1100.0;
// CAS CI-605 manual, RS-232 chapter: with the transmit interval (menu 2202) at 0 the
// CI-600A sends one frame per A/D reading, and the A/D rate (menu 2102) is at most 200
// readings/s (10, 15, 40, 100 or 200). At 115200 baud (menu 2203) a 22-byte frame takes
// 1.9 ms, so the line is not the limit.
inline constexpr double kIndicatorMaxFrameRate_hz = 200.0;

// Throws std::invalid_argument naming the field, the value and the allowed range; a method
// needing more than kIndicatorMaxFrameRate_hz (required_sample_rate_hz()) is refused
// naming menus 2202 and 2102.
void validate(const TestMethod& m);

// True if a and b differ in nothing but their version.
bool same_content(const TestMethod& a, const TestMethod& b);

// "NAME" (version empty: the latest) or "NAME@V". Throws std::invalid_argument for an
// empty name or a version that is not a positive integer.
struct MethodRef {
  std::string name;
  std::optional<int> version;
};
MethodRef parse_method_ref(std::string_view text);

// The paper's three protocols: 50, 250 and 500 mm/min penetration, 5 mm/min extraction,
// 30 mm depth. Named "paper-50", "paper-250", "paper-500".
const std::vector<TestMethod>& builtin_methods();
std::optional<TestMethod> find_builtin_method(std::string_view name);
// The protocol for a penetration speed: the built-in paper-<speed> if there is one, else
// paper-500 with that speed (named "custom-<speed>"); validated.
TestMethod paper_method_at_speed(double penetration_speed_mm_min);

// The keys of a method file, in file order: name, version, description, then the fields.
// `unit` is empty for the text and boolean keys; `doc` says what the field is.
struct MethodKey {
  const char* key;
  const char* unit;
  const char* doc;
};
const std::vector<MethodKey>& method_keys();

// JSON (de)serialisation for storage, the control socket and method files. method_from_json
// throws std::invalid_argument naming the offending key (an unknown key: with the known
// ones) and validate()s the result. Missing keys keep TestMethod's defaults.
std::string to_json(const TestMethod& m);
TestMethod method_from_json(std::string_view json);

// TOML (toml++) for method files a technician edits: to_toml writes every key with its unit
// and default as a comment; method_from_toml(to_toml(m)) == m. Same rules as the JSON.
std::string to_toml(const TestMethod& m);
TestMethod method_from_toml(std::string_view toml);

// `rig method copy --set key=value ...`: returns m with the keys set from their text
// ("true" / "false" for zero_indicator, a number for the numeric keys), validate()d once
// all are applied. Throws std::invalid_argument naming the key (unknown: with the known
// ones) or the value.
TestMethod with_settings(const TestMethod& m, const std::vector<std::pair<std::string, std::string>>& settings);

}  // namespace rig::common
