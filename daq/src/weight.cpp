#include "rig/daq/weight.hpp"

#include <cstdint>

#include "rig/common/units.hpp"

namespace rig::daq {

std::optional<double> parse_weight_field(std::string_view f) {
  // CI-605 manual, RS-232 chapter (menu 2206): bytes 9-16 are the weight, 8 characters
  // with sign and decimal point, space- or zero-padded.
  if (f.size() != 8) return std::nullopt;
  std::size_t i = 0;
  while (i < f.size() && f[i] == ' ') ++i;  // space padding (leading only)
  bool negative = false;
  if (i < f.size() && (f[i] == '-' || f[i] == '+')) {
    negative = f[i] == '-';
    ++i;
    // Tolerated: some firmware puts the sign in column 0 and pads after it ("-   0.52").
    while (i < f.size() && f[i] == ' ') ++i;
  }
  if (i == f.size()) return std::nullopt;  // blanks or a lone sign: no digits
  std::uint64_t mantissa = 0;
  int decimals = 0;
  int digits = 0;
  bool point = false;
  for (; i < f.size(); ++i) {
    const char c = f[i];
    if (c >= '0' && c <= '9') {
      mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');  // <= 8 digits: no overflow
      ++digits;
      if (point) ++decimals;
    } else if (c == '.') {
      if (point) return std::nullopt;  // two decimal points
      point = true;
    } else {
      return std::nullopt;  // sign in the middle, trailing space, letter, control byte...
    }
  }
  if (digits == 0) return std::nullopt;  // "      ." or "   -.  "
  double v = static_cast<double>(mantissa);
  for (int d = 0; d < decimals; ++d) v /= 10.0;
  return negative ? -v : v;
}

std::optional<WeightUnit> parse_unit_field(std::string_view f) {
  // CI-605 manual, RS-232 chapter: bytes 18-19 are the unit, "kg", " g", "lb" or "t "
  // (two bytes, space-padded).
  if (f == "kg") return WeightUnit::kg;
  if (f == " g") return WeightUnit::g;
  if (f == "lb") return WeightUnit::lb;
  if (f == "t ") return WeightUnit::t;
  return std::nullopt;
}

std::string_view unit_field(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return "kg";
    case WeightUnit::g: return " g";
    case WeightUnit::lb: return "lb";
    case WeightUnit::t: return "t ";
  }
  return "kg";
}

std::string_view unit_name(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return "kg";
    case WeightUnit::g: return "g";
    case WeightUnit::lb: return "lb";
    case WeightUnit::t: return "t";
  }
  return "kg";
}

std::optional<WeightUnit> unit_from_name(std::string_view n) {
  if (n == "kg") return WeightUnit::kg;
  if (n == "g") return WeightUnit::g;
  if (n == "lb") return WeightUnit::lb;
  if (n == "t") return WeightUnit::t;
  return std::nullopt;
}

double newtons_per_unit(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return common::kNewtonPerKgf;
    case WeightUnit::g: return common::kNewtonPerKgf / 1000.0;
    case WeightUnit::lb: return common::kNewtonPerLbf;
    case WeightUnit::t: return common::kNewtonPerTonneForce;
  }
  return common::kNewtonPerKgf;
}

}  // namespace rig::daq
