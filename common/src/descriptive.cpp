#include "rig/common/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rig::common {

double standard_error(const Summary& s) {
  return s.n > 1 ? s.sd / std::sqrt(static_cast<double>(s.n)) : 0.0;
}

double relative_standard_error(const Summary& s) {
  const double se = standard_error(s);
  if (se == 0.0) return 0.0;
  return s.mean != 0.0 ? se / std::abs(s.mean) : std::numeric_limits<double>::infinity();
}

std::size_t sample_size_for_relative_se(const Summary& s, double target) {
  if (!(target > 0.0) || !std::isfinite(target))
    throw std::invalid_argument("the target relative standard error must be a number > 0");
  if (s.n < 2) return 2;
  if (s.sd == 0.0) return s.n;
  if (s.mean == 0.0) return std::numeric_limits<std::size_t>::max();
  const double cv = s.sd / std::abs(s.mean);
  const double n = std::ceil((cv / target) * (cv / target) - 1e-9);  // exact squares stay put
  if (!(n < 1e15)) return std::numeric_limits<std::size_t>::max();
  return std::max(s.n, static_cast<std::size_t>(n));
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
