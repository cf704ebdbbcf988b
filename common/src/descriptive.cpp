#include "rig/common/descriptive.hpp"

#include <algorithm>
#include <cmath>

namespace rig::common {

double standard_error(const Summary& s) {
  return s.n > 1 ? s.sd / std::sqrt(static_cast<double>(s.n)) : 0.0;
}

Summary summarize(std::span<const double> x) {
  Summary s;
  s.n = x.size();
  if (x.empty()) return s;
  // Two-pass mean/variance: exact enough for replicate series of tens of values.
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  s.cv_pct = s.mean != 0.0 ? 100.0 * s.sd / std::abs(s.mean) : 0.0;
  auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  s.min = *mn;
  s.max = *mx;
  return s;
}

}  // namespace rig::common
