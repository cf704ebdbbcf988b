#include "rig/emulate/faults.hpp"

#include <stdexcept>
#include <string>

namespace rig::emulate {

void FaultSettings::validate() const {
  auto rate = [](double r, const char* key) {
    if (!(r >= 0.0 && r <= 1.0)) throw std::invalid_argument(std::string("faults: '") + key + "' must be a probability 0-1");
  };
  rate(garbage_rate, "garbage");
  rate(truncate_rate, "truncate");
  rate(drop_rate, "drop");
  if (burst_frames < 0) throw std::invalid_argument("faults: 'burst' must be >= 0");
  if (ignore_stops < 0) throw std::invalid_argument("faults: 'ignore-stops' must be >= 0");
}

std::string mangle_frame(const FaultSettings& f, const std::string& frame, std::mt19937_64& rng,
                         FaultCounters& counters) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  if (f.drop_rate > 0.0 && u01(rng) < f.drop_rate) {
    ++counters.dropped;
    return {};
  }
  std::string out;
  if (f.garbage_rate > 0.0 && u01(rng) < f.garbage_rate) {
    std::uniform_int_distribution<int> count(1, 8), byte(0, 255);
    const int n = count(rng);
    for (int i = 0; i < n; ++i) out += static_cast<char>(byte(rng));
    counters.garbage_bytes += static_cast<std::uint64_t>(n);
  }
  if (f.truncate_rate > 0.0 && frame.size() > 1 && u01(rng) < f.truncate_rate) {
    std::uniform_int_distribution<std::size_t> keep(1, frame.size() - 1);
    out += frame.substr(0, keep(rng));
    ++counters.truncated;
  } else {
    out += frame;
  }
  return out;
}

}  // namespace rig::emulate
