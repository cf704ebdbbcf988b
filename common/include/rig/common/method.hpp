#pragma once
#include <optional>
#include <string>
#include <string_view>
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

// Throws std::invalid_argument naming the field and the allowed range.
void validate(const TestMethod& m);

// The paper's three protocols: 50, 250 and 500 mm/min penetration, 5 mm/min extraction,
// 30 mm depth. Named "paper-50", "paper-250", "paper-500".
const std::vector<TestMethod>& builtin_methods();
std::optional<TestMethod> find_builtin_method(std::string_view name);
// The protocol for a penetration speed: the built-in paper-<speed> if there is one, else
// paper-500 with that speed (named "custom-<speed>"); validated.
TestMethod paper_method_at_speed(double penetration_speed_mm_min);

// JSON (de)serialisation for storage and the control socket. from_json throws
// std::invalid_argument naming the offending key.
std::string to_json(const TestMethod& m);
TestMethod method_from_json(std::string_view json);

}  // namespace rig::common
