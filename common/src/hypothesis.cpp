#include "rig/common/hypothesis.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rig::common {

PairedTTest paired_t_test(std::span<const double> a, std::span<const double> b, double confidence) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired_t_test: " + std::to_string(a.size()) + " vs " +
                                std::to_string(b.size()) + " values (pairs must match)");
  if (a.size() < 2) throw std::invalid_argument("paired_t_test: needs at least 2 pairs");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("paired_t_test: confidence must be in (0, 1)");
  PairedTTest r;
  r.n = a.size();
  r.confidence = confidence;
  const double n = static_cast<double>(r.n);
  double mean = 0.0;
  for (std::size_t i = 0; i < r.n; ++i) mean += a[i] - b[i];
  mean /= n;
  double ss = 0.0;
  for (std::size_t i = 0; i < r.n; ++i) {
    const double d = a[i] - b[i] - mean;
    ss += d * d;
  }
  r.mean_diff = mean;
  r.sd_diff = std::sqrt(ss / (n - 1.0));
  r.df = n - 1.0;
  const double se = r.sd_diff / std::sqrt(n);
  boost::math::students_t dist(r.df);
  const double tcrit = boost::math::quantile(boost::math::complement(dist, (1.0 - confidence) / 2.0));
  r.ci_low = mean - tcrit * se;
  r.ci_high = mean + tcrit * se;
  if (se == 0.0) {
    if (mean == 0.0) {
      r.t = 0.0;
      r.p_two_sided = 1.0;
    } else {
      r.t = std::copysign(std::numeric_limits<double>::infinity(), mean);
      r.p_two_sided = 0.0;
    }
    return r;
  }
  r.t = mean / se;
  // Two-sided: P(|T| >= |t|) = 2 * Q(|t|), from the complement (upper tail) so that tiny
  // p-values keep their precision.
  r.p_two_sided = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(r.t)));
  if (r.p_two_sided > 1.0) r.p_two_sided = 1.0;
  return r;
}

}  // namespace rig::common
