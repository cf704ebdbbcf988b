// Mark-10 ESM303/ESM301 PC-control command set (ESM303 user guide, PC control).
#include "rig/daq/esm303_protocol.hpp"

#include <cmath>
#include <cstdio>

#include "rig/common/units.hpp"
#include "rig/daq/errors.hpp"

namespace rig::daq::esm303 {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A decimal number at the start of `s`: [+-]? digits [. digits]? with at least one digit.
// Advances `s` past it.
std::optional<double> take_number(std::string_view& s) {
  std::size_t i = 0;
  bool neg = false;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) neg = s[i++] == '-';
  double v = 0.0, scale = 1.0;
  int digits = 0;
  bool point = false;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (c >= '0' && c <= '9') {
      if (point) {
        scale /= 10.0;
        v += (c - '0') * scale;
      } else {
        v = v * 10.0 + (c - '0');
      }
      if (++digits > 12) return std::nullopt;  // no stand reply has that many digits
    } else if (c == '.' && !point) {
      point = true;
    } else {
      break;
    }
  }
  if (digits == 0) return std::nullopt;
  s.remove_prefix(i);
  return neg ? -v : v;
}

common::Result<std::string> encode_limit(char cmd, double travel_mm) {
  if (!std::isfinite(travel_mm) || std::fabs(travel_mm) > kMaxLimit_mm + 1e-9)
    return make_error(errc::bad_argument, std::string("ESM303 limit '") + cmd + "' of " +
                                              std::to_string(travel_mm) +
                                              " mm does not fit 3 integer digits and 2 decimals");
  const double r = std::round(travel_mm * 100.0) / 100.0;
  char buf[16];
  // "g-007.52" / "h010.70": sign only when negative, zero-padded to 3.2 digits.
  std::snprintf(buf, sizeof buf, "%c%s%06.2f", cmd, r < 0 ? "-" : "", std::fabs(r));
  return std::string(buf);
}

}  // namespace

common::Result<std::string> encode_set_speed(double mm_min) {
  if (!std::isfinite(mm_min) || mm_min < kMinSpeed_mm_min - 1e-9 || mm_min > kMaxSpeed_mm_min + 1e-9)
    return make_error(errc::bad_argument, "ESM303 speed " + std::to_string(mm_min) +
                                              " mm/min is outside 0.5..1100 mm/min");
  char buf[16];
  // 'e', 4 integer digits, '.', 1 decimal: 500 -> "e0500.0", 5 -> "e0005.0".
  std::snprintf(buf, sizeof buf, "e%06.1f", std::round(mm_min * 10.0) / 10.0);
  return std::string(buf);
}

common::Result<std::string> encode_lower_limit(double travel_mm) { return encode_limit('g', travel_mm); }
common::Result<std::string> encode_upper_limit(double travel_mm) { return encode_limit('h', travel_mm); }

std::optional<double> parse_travel(std::string_view line) {
  std::string_view s = trim(line);
  auto v = take_number(s);
  if (!v) return std::nullopt;
  s = trim(s);
  if (s == "mm") return *v;
  if (s == "in") return *v * 25.4;
  return std::nullopt;
}

std::optional<StandStatus> parse_status(std::string_view line) {
  std::string_view s = trim(line);
  if (s.size() != 2) return std::nullopt;
  StandStatus st;
  switch (s[0]) {
    case 'U': st.direction = Direction::up; break;
    case 'D': st.direction = Direction::down; break;
    case 'S': st.direction = Direction::stopped; break;
    default: return std::nullopt;
  }
  switch (s[1]) {
    case 'C': st.mode = StandMode::c; break;
    case 'L': st.mode = StandMode::l; break;
    case 'M': st.mode = StandMode::m; break;
    default: return std::nullopt;
  }
  return st;
}

std::optional<double> parse_speed(std::string_view line) {
  std::string_view s = trim(line);
  auto v = take_number(s);
  if (!v || *v < 0) return std::nullopt;
  s = trim(s);
  if (s.empty() || s == "mm/min") return *v;
  return std::nullopt;
}

std::optional<TravelForce> parse_travel_force(std::string_view line) {
  const auto comma = line.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  auto travel = parse_travel(line.substr(0, comma));
  if (!travel) return std::nullopt;
  std::string_view s = trim(line.substr(comma + 1));
  auto f = take_number(s);
  if (!f) return std::nullopt;
  s = trim(s);
  double n_per_unit = 0.0;
  if (s == "N") n_per_unit = 1.0;
  else if (s == "kN") n_per_unit = 1000.0;
  else if (s == "kgF" || s == "kgf") n_per_unit = common::kNewtonPerKgf;
  else if (s == "gF" || s == "gf") n_per_unit = common::kNewtonPerKgf / 1000.0;
  else if (s == "lbF" || s == "lbf") n_per_unit = common::kNewtonPerLbf;
  else if (s == "ozF" || s == "ozf") n_per_unit = common::kNewtonPerLbf / 16.0;
  else return std::nullopt;
  return TravelForce{*travel, *f * n_per_unit};
}

std::string format_travel_reply(double travel_mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f mm\r\n", std::round(travel_mm * 100.0) / 100.0 + 0.0);
  return buf;
}

std::string format_status_reply(StandStatus s) {
  std::string r;
  r += s.direction == Direction::up ? 'U' : s.direction == Direction::down ? 'D' : 'S';
  r += s.mode == StandMode::c ? 'C' : s.mode == StandMode::l ? 'L' : 'M';
  return r + "\r\n";
}

std::string format_speed_reply(double mm_min) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06.1f\r\n", mm_min);
  return buf;
}

}  // namespace rig::daq::esm303
