#pragma once
#include <cstddef>
#include <span>

namespace rig::common {

// Paired (dependent-samples) Student t-test of H0: mean(a - b) = 0, as the paper uses
// to compare measured and DEM-predicted forces per condition (§3.3).
// d_i = a_i - b_i; t = mean(d) / (sd(d) / sqrt(n)), df = n - 1; the two-sided p-value
// and the confidence interval come from Boost.Math's students_t distribution.
struct PairedTTest {
  std::size_t n = 0;
  double mean_diff = 0.0;  // mean of a - b
  double sd_diff = 0.0;    // sample SD of a - b
  double t = 0.0;
  double df = 0.0;
  double p_two_sided = 1.0;
  double ci_low = 0.0, ci_high = 0.0;  // confidence interval of mean(a - b)
  double confidence = 0.95;
};

// Throws std::invalid_argument for unequal lengths or n < 2. When every difference is
// equal (sd = 0) t is 0 with p = 1 if the mean difference is 0, else +-infinity with p = 0.
PairedTTest paired_t_test(std::span<const double> a, std::span<const double> b,
                          double confidence = 0.95);

}  // namespace rig::common
