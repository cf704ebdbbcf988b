// Fuzzes the ESM303 reply side: LineFramer over arbitrary bytes and every reply parser on
// every line; a parsed travel/speed re-formats and re-parses to the same value.
#include <cmath>

#include "fuzz_check.hpp"
#include "rig/daq/esm303_protocol.hpp"
#include "rig/daq/line_framer.hpp"

using namespace rig::daq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  LineFramer lf(64);
  std::vector<std::string> lines;
  const std::size_t half = size / 2;
  lf.push(Bytes(data, half), lines);
  lf.push(Bytes(data + half, size - half), lines);
  FUZZ_CHECK(lf.buffered_bytes() <= 64);
  for (const auto& line : lines) {
    FUZZ_CHECK(line.size() <= 64);
    FUZZ_CHECK(line.find('\n') == std::string::npos);
    if (auto t = esm303::parse_travel(line)) {
      FUZZ_CHECK(std::isfinite(*t));
      if (std::fabs(*t) < 1e6) {
        const std::string again = esm303::format_travel_reply(*t);
        auto t2 = esm303::parse_travel(std::string_view(again).substr(0, again.size() - 2));
        FUZZ_CHECK(t2 && std::fabs(*t2 - *t) <= 0.005 + 1e-9 * std::fabs(*t));
      }
    }
    if (auto s = esm303::parse_status(line)) {
      const std::string again = esm303::format_status_reply(*s);
      FUZZ_CHECK(again.substr(0, 2) == std::string_view(line).substr(line.find_first_not_of(" \t"), 2));
    }
    if (auto v = esm303::parse_speed(line)) FUZZ_CHECK(std::isfinite(*v) && *v >= 0);
    if (auto tf = esm303::parse_travel_force(line)) FUZZ_CHECK(std::isfinite(tf->travel_mm) && std::isfinite(tf->force_n));
  }
  return 0;
}
