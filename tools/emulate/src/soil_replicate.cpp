#include "rig/emulate/soil_replicate.hpp"

#include <algorithm>
#include <cmath>

namespace rig::emulate {
namespace {

// splitmix64 (Steele, Lea, Flood 2014): a counter-based generator, one call per draw.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform in (0, 1]: never 0, so the logarithm below is finite.
double unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 1.0) * 0x1.0p-53; }

}  // namespace

ReplicateFactors replicate_factors(std::uint64_t seed, std::uint64_t penetration, double sd_pct) {
  if (sd_pct == 0.0) return {};
  const std::uint64_t key = splitmix64(seed ^ splitmix64(penetration));
  const double r = std::sqrt(-2.0 * std::log(unit(splitmix64(key))));
  const double a = 2.0 * 3.14159265358979323846 * unit(splitmix64(key + 1));
  const double z1 = std::clamp(r * std::cos(a), -3.0, 3.0), z2 = std::clamp(r * std::sin(a), -3.0, 3.0);
  const double s = sd_pct / 100.0;
  return {1.0 + s * z1, 1.0 + s * z2};
}

}  // namespace rig::emulate
