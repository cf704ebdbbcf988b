// TestMethod as text: JSON (storage, control socket, method files), TOML (method files a
// technician edits) and one `key=value` setting (`rig method copy --set`).
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>
#include <type_traits>

#include "rig/common/method.hpp"
#include "rig/common/text.hpp"  // shortest_number

namespace rig::common {

#define RIG_METHOD_FIELDS(X)                                                             \
  X(zero_indicator) X(approach_speed_mm_min) X(contact_threshold_n) X(max_approach_mm)   \
  X(fast_approach_mm) X(fast_approach_speed_mm_min)                                      \
  X(penetration_depth_mm) X(penetration_speed_mm_min) X(hold_s) X(extraction_speed_mm_min) \
  X(baseline_band_n) X(extraction_overtravel_mm) X(return_speed_mm_min) X(return_height_mm) \
  X(force_limit_n) X(min_samples_per_mm)

// Units and meanings as in method.hpp (where each default's source is given).
const std::vector<MethodKey>& method_keys() {
  static const std::vector<MethodKey> keys = {
      {"name", "", "letters, digits, '-', '_', '.'; a new name or a new version of a stored one"},
      {"version", "", "numbered by the database (rig method add): ignored when adding"},
      {"description", "", "free text"},
      {"zero_indicator", "", "zero the indicator with the cone clear of the soil"},
      {"approach_speed_mm_min", "mm/min", "down until contact"},
      {"contact_threshold_n", "N", "force that means contact"},
      {"max_approach_mm", "mm", "give up without contact after this travel"},
      {"fast_approach_mm", "mm", "first travel of the approach at the fast speed (0: off)"},
      {"fast_approach_speed_mm_min", "mm/min", "speed of that first travel"},
      {"penetration_depth_mm", "mm", "depth below the contact point"},
      {"penetration_speed_mm_min", "mm/min", "down to the depth (paper §2.3: 50, 250, 500)"},
      {"hold_s", "s", "wait at depth"},
      {"extraction_speed_mm_min", "mm/min", "up until the force is back at baseline (paper §2.3: 5)"},
      {"baseline_band_n", "N", "|force| within this of zero = baseline"},
      {"extraction_overtravel_mm", "mm", "extra travel above contact while waiting for baseline"},
      {"return_speed_mm_min", "mm/min", "up to the park height"},
      {"return_height_mm", "mm", "park height above contact"},
      {"force_limit_n", "N", "abort above this force (90 % of 981 N, paper Table 2)"},
      {"min_samples_per_mm", "1/mm", "force samples per mm of penetration at least"},
  };
  return keys;
}

namespace {

std::string known_keys() {
  std::string out;
  for (const auto& k : method_keys()) out += (out.empty() ? "" : ", ") + std::string(k.key);
  return out;
}

bool is_known(std::string_view key) {
  const auto& keys = method_keys();
  return std::any_of(keys.begin(), keys.end(), [&](const MethodKey& k) { return key == k.key; });
}

[[noreturn]] void bad_key(const char* what, const std::string& key, const std::string& why) {
  throw std::invalid_argument(std::string(what) + ": key '" + key + "' " + why);
}

// One key of j into out, with the type checked strictly (a boolean is not a speed, a
// fraction is not a version).
template <class T>
void read_key(const nlohmann::json& j, const char* what, const char* key, T& out) {
  if (!j.contains(key)) return;
  const auto& v = j.at(key);
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) bad_key(what, key, "must be true or false");
    out = v.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    // nlohmann converts a JSON float to an int with a bare cast (UB out of range, e.g.
    // 1e99): integers only, range-checked.
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t{INT64_MAX}))
      bad_key(what, key, "must be an integer");
    const auto x = v.get<std::int64_t>();
    if (x < std::numeric_limits<T>::min() || x > std::numeric_limits<T>::max()) bad_key(what, key, "is out of range");
    out = static_cast<T>(x);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) bad_key(what, key, "must be a number");
    out = v.get<double>();
  } else {
    if (!v.is_string()) bad_key(what, key, "must be a string");
    out = v.get<std::string>();
  }
}

TestMethod method_from_object(const nlohmann::json& j, const char* what) {
  if (!j.is_object()) throw std::invalid_argument(std::string(what) + ": not an object");
  for (const auto& [k, v] : j.items())
    if (!is_known(k)) bad_key(what, k, "is unknown (known keys: " + known_keys() + ")");
  TestMethod m;
  read_key(j, what, "name", m.name);
  read_key(j, what, "version", m.version);
  read_key(j, what, "description", m.description);
#define X(f) read_key(j, what, #f, m.f);
  RIG_METHOD_FIELDS(X)
#undef X
  validate(m);
  return m;
}

nlohmann::ordered_json to_object(const TestMethod& m) {
  nlohmann::ordered_json j;
  j["name"] = m.name;
  j["version"] = m.version;
  j["description"] = m.description;
#define X(f) j[#f] = m.f;
  RIG_METHOD_FIELDS(X)
#undef X
  return j;
}

// A TOML document's top level as JSON (numbers, strings, booleans only), so both file
// formats go through method_from_object's checks.
nlohmann::json toml_to_json(const toml::table& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    if (auto s = node.value_exact<std::string>()) j[key] = *s;
    else if (auto i = node.value_exact<std::int64_t>()) j[key] = *i;
    else if (auto d = node.value_exact<double>()) j[key] = *d;
    else if (auto b = node.value_exact<bool>()) j[key] = *b;
    else if (!is_known(key)) bad_key("method TOML", key, "is unknown (known keys: " + known_keys() + ")");
    else bad_key("method TOML", key, "must be a number, a string or a boolean");
  }
  return j;
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& s) {
  std::ostringstream o;
  o << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') o << '\\' << c;
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o << buf;
    } else o << c;
  }
  o << '"';
  return o.str();
}

// A TOML float that reads back bit-identical ("500.0", "0.2", "1e-05").
std::string toml_float(double v) {
  std::string s = shortest_number(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "n": inf, nan
  return s;
}

}  // namespace

std::string to_json(const TestMethod& m) { return to_object(m).dump(); }

TestMethod method_from_json(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range (406) for a number beyond a double
    throw std::invalid_argument(std::string("method JSON: ") + e.what());
  }
  return method_from_object(j, "method JSON");
}

std::string to_toml(const TestMethod& m) {
  const nlohmann::ordered_json j = to_object(m);
  const nlohmann::json defaults = to_object(TestMethod{});
  std::ostringstream o;
  o << "# SoilRig test method (rig method add FILE.toml). Units in the key names; each line\n"
       "# says what the key is and its default (the sources: common/include/rig/common/method.hpp).\n";
  for (const auto& k : method_keys()) {
    const auto& v = j.at(k.key);
    std::string text;
    if (v.is_string()) text = toml_string(v.get<std::string>());
    else if (v.is_boolean()) text = v.get<bool>() ? "true" : "false";
    else if (v.is_number_integer()) text = std::to_string(v.get<std::int64_t>());
    else text = toml_float(v.get<double>());
    o << k.key << " = " << text << "  # " << k.doc;
    const auto& d = defaults.at(k.key);
    if (!d.is_string() && std::string_view(k.key) != "version")
      o << "; default " << (d.is_boolean() ? (d.get<bool>() ? "true" : "false") : shortest_number(d.get<double>()))
        << (*k.unit ? " " : "") << k.unit;
    o << "\n";
  }
  return o.str();
}

TestMethod method_from_toml(std::string_view text) {
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << "method TOML: line " << e.source().begin.line << ", column " << e.source().begin.column << ": "
      << e.description();
    throw std::invalid_argument(o.str());
  }
  return method_from_object(toml_to_json(t), "method TOML");
}

TestMethod with_settings(const TestMethod& m, const std::vector<std::pair<std::string, std::string>>& settings) {
  const char* what = "--set";
  nlohmann::json j = nlohmann::json::parse(to_json(m));
  for (const auto& [key, value] : settings) {
    if (!is_known(key)) bad_key(what, key, "is unknown (known keys: " + known_keys() + ")");
    if (key == "name" || key == "version")
      bad_key(what, key, "cannot be set: the name is the copy's, the version is numbered by the database");
    auto& slot = j[key];
    if (slot.is_string()) {
      slot = value;
    } else if (slot.is_boolean()) {
      if (value != "true" && value != "false") bad_key(what, key, "must be true or false, not '" + value + "'");
      slot = value == "true";
    } else {
      double x = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
      if (value.empty() || ec != std::errc{} || ptr != value.data() + value.size())
        bad_key(what, key, "must be a number, not '" + value + "'");
      slot = x;
    }
  }
  return method_from_object(j, what);  // validated once, with every setting applied
}

}  // namespace rig::common
