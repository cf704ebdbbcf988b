#pragma once
#include <cstddef>
#include <span>

namespace rig::common {

// Agreement between measured and predicted values (paper §3.3: R², RMSE, MAE, MAPE).
//
// r2 is the coefficient of determination of the predictions against the measurements,
//   R² = 1 - SS_res / SS_tot,  SS_res = Σ (y_i - ŷ_i)²,  SS_tot = Σ (y_i - ȳ)²,
// i.e. the fit to the 1:1 line, not the squared correlation (which forgives a constant
// bias or a wrong slope). It can be negative. pearson_r2 is the squared correlation,
// reported alongside because some papers call that "R²".
// rmse = sqrt(SS_res / n), mae = Σ|y - ŷ| / n (both in the unit of y),
// mape_pct = 100/n Σ |(y - ŷ)/y| over the points with y != 0 (mape_n of them).
struct FitMetrics {
  std::size_t n = 0;
  double r2 = 0.0;
  double pearson_r2 = 0.0;
  double rmse = 0.0;
  double mae = 0.0;
  double mape_pct = 0.0;
  std::size_t mape_n = 0;
  double mean_bias = 0.0;  // Σ (ŷ - y) / n: positive when the predictions are high
};

// Throws std::invalid_argument if the spans differ in length or are empty.
// With n = 1 or constant measurements (SS_tot = 0) r2 is 1 for a perfect fit and
// -infinity otherwise; pearson_r2 is 0 when either side is constant.
FitMetrics fit_metrics(std::span<const double> measured, std::span<const double> predicted);

}  // namespace rig::common
