#pragma once
#include <cstddef>
#include <span>

namespace rig::common {

// Descriptive statistics of replicate series (n, mean, sample SD, CV).
struct Summary {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;      // sample standard deviation (n - 1); 0 for n < 2
  double cv_pct = 0.0;  // 100 * sd / |mean|; 0 when mean is 0
  double min = 0.0;
  double max = 0.0;
};

Summary summarize(std::span<const double> x);

// The standard error of the mean, sd / √n; 0 for n < 2.
double standard_error(const Summary& s);

// The standard error as a fraction of |mean| (0.03: 3 %); 0 for n < 2 or when sd is 0,
// infinity for a zero mean with a spread.
double relative_standard_error(const Summary& s);

// The sample size at which a mean with this sample's CV would have a relative standard
// error of at most `target` (a fraction > 0): ⌈(CV / target)²⌉, never below s.n; 2 from a
// sample of fewer than 2 (no spread known yet). SIZE_MAX when it cannot be reached (a zero
// mean with a spread). Throws std::invalid_argument for a target that is not > 0.
std::size_t sample_size_for_relative_se(const Summary& s, double target);

}  // namespace rig::common
