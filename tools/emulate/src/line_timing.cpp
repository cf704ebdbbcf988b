#include "rig/emulate/line_timing.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace rig::emulate {

std::string Framing::to_string() const {
  return std::to_string(data_bits) + parity + std::to_string(stop_bits);
}

Framing parse_framing(std::string_view s) {
  static constexpr std::array<std::string_view, 6> kAllowed{"8N1", "7E1", "7O1", "7O2", "8E1", "8O1"};
  if (std::find(kAllowed.begin(), kAllowed.end(), s) == kAllowed.end())
    throw std::invalid_argument("framing '" + std::string(s) + "': expected one of 8N1 7E1 7O1 7O2 8E1 8O1 (menu 2203/2204)");
  return Framing{s[0] - '0', s[1], s[2] - '0'};
}

void validate_baud(int baud) {
  static constexpr std::array<int, 8> kAllowed{1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200};
  if (std::find(kAllowed.begin(), kAllowed.end(), baud) == kAllowed.end())
    throw std::invalid_argument("baud " + std::to_string(baud) +
                                ": expected 1200, 2400, 4800, 9600, 19200, 38400, 57600 or 115200");
}

void validate_adc_rate(int per_s) {
  static constexpr std::array<int, 5> kAllowed{10, 15, 40, 100, 200};
  if (std::find(kAllowed.begin(), kAllowed.end(), per_s) == kAllowed.end())
    throw std::invalid_argument("adc-rate " + std::to_string(per_s) + ": expected 10, 15, 40, 100 or 200 (menu 2102)");
}

double line_time_s(std::size_t bytes, int baud, const Framing& framing) {
  return static_cast<double>(bytes) * framing.bits_per_char() / static_cast<double>(baud);
}

double frame_period_s(int interval_10ms, int adc_per_s, int baud, const Framing& framing,
                      std::size_t frame_bytes) {
  const double tx = interval_10ms > 0 ? interval_10ms * 0.010 : 1.0 / adc_per_s;
  return std::max(tx, line_time_s(frame_bytes, baud, framing));
}

}  // namespace rig::emulate
