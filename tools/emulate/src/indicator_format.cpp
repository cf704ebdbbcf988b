#include "rig/emulate/indicator_format.hpp"

#include <rig/common/units.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rig::emulate {

FrameFormat parse_frame_format(std::string_view s) {
  if (s == "cas22") return FrameFormat::cas22;
  if (s == "cas10") return FrameFormat::cas10;
  if (s == "and18") return FrameFormat::and18;
  throw std::invalid_argument("frame format '" + std::string(s) + "': expected cas22, cas10 or and18");
}
Padding parse_padding(std::string_view s) {
  if (s == "space") return Padding::space;
  if (s == "zero") return Padding::zero;
  throw std::invalid_argument("padding '" + std::string(s) + "': expected space or zero");
}
WeightUnit parse_weight_unit(std::string_view s) {
  if (s == "kg") return WeightUnit::kg;
  if (s == "g") return WeightUnit::g;
  if (s == "lb") return WeightUnit::lb;
  if (s == "t") return WeightUnit::t;
  throw std::invalid_argument("unit '" + std::string(s) + "': expected kg, g, lb or t");
}
std::string_view to_string(FrameFormat f) {
  switch (f) {
    case FrameFormat::cas22: return "cas22";
    case FrameFormat::cas10: return "cas10";
    case FrameFormat::and18: return "and18";
  }
  return "?";
}
std::string_view to_string(Padding p) { return p == Padding::space ? "space" : "zero"; }
std::string_view to_string(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return "kg";
    case WeightUnit::g: return "g";
    case WeightUnit::lb: return "lb";
    case WeightUnit::t: return "t";
  }
  return "?";
}

std::size_t frame_length(FrameFormat f) {
  switch (f) {
    case FrameFormat::cas22: return 22;
    case FrameFormat::cas10: return 10;
    case FrameFormat::and18: return 18;
  }
  return 0;
}

double newtons_per_unit(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return common::kNewtonPerKgf;
    case WeightUnit::g: return common::kNewtonPerKgf / 1000.0;
    case WeightUnit::lb: return common::kNewtonPerLbf;
    case WeightUnit::t: return common::kNewtonPerTonneForce;
  }
  return 1.0;
}

double default_resolution(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return 0.02;
    case WeightUnit::g: return 20.0;
    case WeightUnit::lb: return 0.05;
    case WeightUnit::t: return 0.00002;
  }
  return 0.02;
}

int decimals_for(double resolution) {
  for (int d = 0; d <= 6; ++d) {
    const double scaled = resolution * std::pow(10.0, d);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

std::string format_weight(long long counts, double resolution, Padding padding) {
  constexpr std::size_t kWidth = 8;
  const int decimals = decimals_for(resolution);
  // The displayed number as an integer in units of 10^-decimals: exact, no float printing.
  const long long step = std::llround(resolution * std::pow(10.0, decimals));
  long long scaled = counts * step;
  const bool negative = scaled < 0;
  const std::size_t point = decimals > 0 ? 1 : 0;
  // Largest magnitude that fits: all digit positions left after sign and point.
  const std::size_t digit_room = kWidth - point - (negative ? 1 : 0);
  long long max_mag = 1;
  for (std::size_t i = 0; i < digit_room; ++i) max_mag *= 10;
  long long mag = std::min(std::llabs(scaled), max_mag - 1);

  std::string digits = std::to_string(mag);
  if (decimals > 0) {
    if (digits.size() <= static_cast<std::size_t>(decimals))
      digits.insert(0, static_cast<std::size_t>(decimals) + 1 - digits.size(), '0');
    digits.insert(digits.size() - static_cast<std::size_t>(decimals), ".");
  }
  std::string out;
  if (padding == Padding::zero) {
    const std::size_t fill = kWidth - digits.size() - (negative ? 1 : 0);
    if (negative) out += '-';
    out.append(fill, '0');
    out += digits;
  } else {
    if (negative) digits.insert(0, "-");
    out.append(kWidth - digits.size(), ' ');
    out += digits;
  }
  return out;
}

std::string_view unit_field(WeightUnit u) {
  switch (u) {
    case WeightUnit::kg: return "kg";
    case WeightUnit::g: return " g";
    case WeightUnit::lb: return "lb";
    case WeightUnit::t: return "t ";
  }
  return "??";
}

std::string_view stability_field(Stability s) {
  switch (s) {
    case Stability::stable: return "ST";
    case Stability::unstable: return "US";
    case Stability::overload: return "OL";
  }
  return "??";
}

std::uint8_t lamp_byte(const FrameContent& c) {
  std::uint8_t b = kLampAlways | c.lamp_extra_bits;
  if (c.stability == Stability::stable) b |= kLampStable;
  if (c.net) b |= kLampTare;
  if (c.at_zero) b |= kLampZero;
  return b;
}

std::string encode_frame(const FrameStyle& style, const FrameContent& c) {
  const std::string weight = format_weight(c.counts, style.resolution, style.padding);
  std::string f;
  f.reserve(frame_length(style.format));
  switch (style.format) {
    case FrameFormat::cas22:
      f += stability_field(c.stability);
      f += ',';
      f += c.net ? "NT" : "GS";
      f += ',';
      f += static_cast<char>(c.device_id);
      f += static_cast<char>(lamp_byte(c));
      f += ',';
      f += weight;
      f += ' ';
      f += unit_field(style.unit);
      break;
    case FrameFormat::cas10:
      f += weight;
      break;
    case FrameFormat::and18:
      f += stability_field(c.stability);
      f += ',';
      f += c.net ? "NT" : "GS";
      f += ',';
      f += weight;
      f += unit_field(style.unit);
      break;
  }
  f += "\r\n";
  return f;
}

}  // namespace rig::emulate
