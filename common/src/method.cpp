#include "rig/common/method.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/common/units.hpp"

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
          std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
              "] " + unit);
}
}  // namespace

void validate(const TestMethod& m) {
  require(!m.name.empty(), "name", "must not be empty");
  for (char c : m.name)
    require(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.', "name",
            "only letters, digits, '-', '_' and '.' are allowed");
  require(m.version >= 1, "version", "must be >= 1");
  // Speeds: the ESM303 runs 0.5..1100 mm/min (Mark-10 spec); the protocol is 5..500.
  range(m.approach_speed_mm_min, "approach_speed_mm_min", 0.5, 1100, "mm/min");
  range(m.penetration_speed_mm_min, "penetration_speed_mm_min", 0.5, 1100, "mm/min");
  range(m.extraction_speed_mm_min, "extraction_speed_mm_min", 0.5, 1100, "mm/min");
  range(m.return_speed_mm_min, "return_speed_mm_min", 0.5, 1100, "mm/min");
  range(m.contact_threshold_n, "contact_threshold_n", 0.05, 100, "N");
  range(m.max_approach_mm, "max_approach_mm", 0.1, 500, "mm");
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

#define RIG_METHOD_FIELDS(X)                                                             \
  X(zero_indicator) X(approach_speed_mm_min) X(contact_threshold_n) X(max_approach_mm)   \
  X(penetration_depth_mm) X(penetration_speed_mm_min) X(hold_s) X(extraction_speed_mm_min) \
  X(baseline_band_n) X(extraction_overtravel_mm) X(return_speed_mm_min) X(return_height_mm) \
  X(force_limit_n) X(min_samples_per_mm)

std::string to_json(const TestMethod& m) {
  nlohmann::ordered_json j;
  j["name"] = m.name;
  j["version"] = m.version;
  j["description"] = m.description;
#define X(f) j[#f] = m.f;
  RIG_METHOD_FIELDS(X)
#undef X
  return j.dump();
}

TestMethod method_from_json(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range (406) for a number beyond a double
    throw std::invalid_argument(std::string("method JSON: ") + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument("method JSON: not an object");
  TestMethod m;
  static const std::vector<std::string> known = {
      "name", "version", "description",
#define X(f) #f,
      RIG_METHOD_FIELDS(X)
#undef X
  };
  for (const auto& [k, v] : j.items()) {
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw std::invalid_argument("method JSON: unknown key '" + k + "'");
  }
  auto get = [&](const char* key, auto& out) {
    if (!j.contains(key)) return;
    using T = std::decay_t<decltype(out)>;
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // nlohmann converts a JSON float to an int with a bare cast (UB out of range, e.g.
      // 1e99): integers only, range-checked.
      const auto& v = j.at(key);
      if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t{INT64_MAX}))
        throw std::invalid_argument(std::string("method JSON: key '") + key + "' must be an integer");
      const auto x = v.get<std::int64_t>();
      if (x < std::numeric_limits<T>::min() || x > std::numeric_limits<T>::max())
        throw std::invalid_argument(std::string("method JSON: key '") + key + "' is out of range");
      out = static_cast<T>(x);
      return;
    }
    try {
      j.at(key).get_to(out);
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(std::string("method JSON: key '") + key + "' has the wrong type");
    }
  };
  get("name", m.name);
  get("version", m.version);
  get("description", m.description);
#define X(f) get(#f, m.f);
  RIG_METHOD_FIELDS(X)
#undef X
  validate(m);
  return m;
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
