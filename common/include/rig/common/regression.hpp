#pragma once
#include <cstddef>
#include <span>

namespace rig::common {

// Least-squares quadratic regression y = a + b w + c w^2 (paper §3.4: force against
// water content per texture), with its coefficient of determination
// R^2 = 1 - SS_res / SS_tot and the residual RMSE sqrt(SS_res / n).
struct QuadraticFit {
  double a = 0.0, b = 0.0, c = 0.0;
  double r2 = 0.0;
  double rmse = 0.0;
  std::size_t n = 0;
  double operator()(double w) const { return a + (b + c * w) * w; }
};

// Throws std::invalid_argument for unequal lengths or fewer than 3 distinct w values.
// With exactly 3 distinct w the fit interpolates the (mean) points.
QuadraticFit fit_quadratic(std::span<const double> w, std::span<const double> y);

}  // namespace rig::common
