#include "rig/common/curve.hpp"

#include <algorithm>

namespace rig::common {

Curve decimate(const Curve& c, std::size_t max_points) {
  if (c.size() <= max_points || max_points < 4) return c;
  // Each bucket contributes its min and max force sample, in time order.
  const std::size_t buckets = (max_points - 2) / 2;
  const std::size_t inner = c.size() - 2;
  Curve out;
  out.reserve(max_points);
  out.push_back(c.front());
  for (std::size_t b = 0; b < buckets; ++b) {
    std::size_t lo = 1 + b * inner / buckets;
    std::size_t hi = 1 + (b + 1) * inner / buckets;
    if (lo >= hi) continue;
    std::size_t imin = lo, imax = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      if (c[i].force_n < c[imin].force_n) imin = i;
      if (c[i].force_n > c[imax].force_n) imax = i;
    }
    out.push_back(c[std::min(imin, imax)]);
    if (imin != imax) out.push_back(c[std::max(imin, imax)]);
  }
  out.push_back(c.back());
  return out;
}

}  // namespace rig::common
