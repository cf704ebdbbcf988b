// TestMethod: its kinematics, its validation against the instruments (ESM303 speeds,
// CI-600A frame rate), the paper's built-in protocols and method references (NAME@V).
#include "rig/common/method.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/common/units.hpp"
#include "rig/common/text.hpp"  // shortest_number

namespace rig::common {

double TestMethod::required_sample_rate_hz() const {
  return mm_per_min_to_mm_per_s(penetration_speed_mm_min) * min_samples_per_mm;
}
double TestMethod::penetration_duration_s() const {
  return penetration_depth_mm / mm_per_min_to_mm_per_s(penetration_speed_mm_min);
}
double TestMethod::extraction_duration_s() const {
  return penetration_depth_mm / mm_per_min_to_mm_per_s(extraction_speed_mm_min);
}

namespace {
void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("method field '") + field + "': " + why);
}
void range(double v, const char* field, double lo, double hi, const char* unit) {
  require(std::isfinite(v) && v >= lo && v <= hi, field,
          shortest_number(v) + " is outside [" + shortest_number(lo) + ", " + shortest_number(hi) + "] " + unit);
}
// The indicator must deliver min_samples_per_mm during the penetration (see
// kIndicatorMaxFrameRate_hz); rigd checks the measured rate again at each start.
void require_resolvable(const TestMethod& m) {
  const double need_hz = m.required_sample_rate_hz();
  if (need_hz <= kIndicatorMaxFrameRate_hz) return;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%g mm/min at %g samples/mm needs %.1f frames/s, more than the CI-600A's %g (menu 2202 "
                "transmit interval 0, menu 2102 A/D rate 200): lower penetration_speed_mm_min to %g or "
                "min_samples_per_mm to %g",
                m.penetration_speed_mm_min, m.min_samples_per_mm, need_hz, kIndicatorMaxFrameRate_hz,
                std::floor(kIndicatorMaxFrameRate_hz / m.min_samples_per_mm * 60.0),
                std::floor(kIndicatorMaxFrameRate_hz / mm_per_min_to_mm_per_s(m.penetration_speed_mm_min) * 10) / 10);
  require(false, "penetration_speed_mm_min", buf);
}
}  // namespace

void validate(const TestMethod& m) {
  require(!m.name.empty(), "name", "must not be empty");
  for (char c : m.name)
    require(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.', "name",
            "only letters, digits, '-', '_' and '.' are allowed");
  require(m.version >= 1, "version", "must be >= 1");
  // Speeds: what the ESM303 runs (kStandMinSpeed_mm_min..kStandMaxSpeed_mm_min); the
  // paper's protocol uses 5..500 (paper §2.3).
  for (auto [v, field] : {std::pair{m.approach_speed_mm_min, "approach_speed_mm_min"},
                          std::pair{m.penetration_speed_mm_min, "penetration_speed_mm_min"},
                          std::pair{m.extraction_speed_mm_min, "extraction_speed_mm_min"},
                          std::pair{m.return_speed_mm_min, "return_speed_mm_min"},
                          std::pair{m.fast_approach_speed_mm_min, "fast_approach_speed_mm_min"}})
    range(v, field, kStandMinSpeed_mm_min, kStandMaxSpeed_mm_min, "mm/min (the ESM303's speed range)");
  range(m.contact_threshold_n, "contact_threshold_n", 0.05, 100, "N");
  range(m.max_approach_mm, "max_approach_mm", 0.1, 500, "mm");
  range(m.fast_approach_mm, "fast_approach_mm", 0, 500, "mm");
  // The slow part finds the contact: some of the approach must be left for it.
  require(m.fast_approach_mm < m.max_approach_mm, "fast_approach_mm",
          shortest_number(m.fast_approach_mm) + " mm must be below max_approach_mm (" +
              shortest_number(m.max_approach_mm) + " mm)");
  // The cone is 31.1 mm tall on a 30 mm cylinder: deeper than 61 mm buries the holder.
  range(m.penetration_depth_mm, "penetration_depth_mm", 0.1, 61.0, "mm");
  range(m.hold_s, "hold_s", 0, 3600, "s");
  range(m.baseline_band_n, "baseline_band_n", 0.0, 50, "N");
  range(m.extraction_overtravel_mm, "extraction_overtravel_mm", 0, 100, "mm");
  range(m.return_height_mm, "return_height_mm", 0, 500, "mm");
  range(m.force_limit_n, "force_limit_n", 1.0, kIndicatorOverload_n, "N");
  range(m.min_samples_per_mm, "min_samples_per_mm", 0.0, 1000, "1/mm");
  require(m.contact_threshold_n < m.force_limit_n, "contact_threshold_n",
          "must be below force_limit_n");
  require_resolvable(m);
}

bool same_content(const TestMethod& a, const TestMethod& b) {
  TestMethod b_as_a = b;
  b_as_a.version = a.version;
  return nlohmann::json::parse(to_json(a)) == nlohmann::json::parse(to_json(b_as_a));
}

MethodRef parse_method_ref(std::string_view text) {
  MethodRef r;
  const auto at = text.rfind('@');
  r.name = std::string(text.substr(0, at));
  if (r.name.empty()) throw std::invalid_argument("method '" + std::string(text) + "': no name");
  if (at == std::string_view::npos) return r;
  const auto v = text.substr(at + 1);
  int version = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), version);
  if (ec != std::errc{} || ptr != v.data() + v.size() || version < 1)
    throw std::invalid_argument("method '" + std::string(text) + "': the version after '@' must be a positive integer");
  r.version = version;
  return r;
}


const std::vector<TestMethod>& builtin_methods() {
  static const std::vector<TestMethod> methods = [] {
    std::vector<TestMethod> v;
    for (double speed : {50.0, 250.0, 500.0}) {
      TestMethod m;
      m.name = "paper-" + std::to_string(static_cast<int>(speed));
      m.version = 1;
      m.penetration_speed_mm_min = speed;
      m.description = "Paper §2.3: 30 mm at " + std::to_string(static_cast<int>(speed)) +
                      " mm/min, extraction at 5 mm/min";
      v.push_back(m);
    }
    return v;
  }();
  return methods;
}

std::optional<TestMethod> find_builtin_method(std::string_view name) {
  for (const auto& m : builtin_methods())
    if (m.name == name) return m;
  return std::nullopt;
}

TestMethod paper_method_at_speed(double speed) {
  for (const auto& m : builtin_methods())
    if (std::abs(m.penetration_speed_mm_min - speed) < 1e-9) return m;
  TestMethod m = *find_builtin_method("paper-500");
  m.penetration_speed_mm_min = speed;
  char buf[32];
  std::snprintf(buf, sizeof buf, "custom-%g", speed);
  m.name = buf;
  m.description = "paper protocol at " + std::string(buf + 7) + " mm/min penetration";
  validate(m);
  return m;
}

}  // namespace rig::common
