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

}  // namespace rig::common
