#include "rig/common/fit_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rig::common {

FitMetrics fit_metrics(std::span<const double> y, std::span<const double> yhat) {
  if (y.size() != yhat.size())
    throw std::invalid_argument("fit_metrics: " + std::to_string(y.size()) + " measured vs " +
                                std::to_string(yhat.size()) + " predicted values");
  if (y.empty()) throw std::invalid_argument("fit_metrics: no values");
  FitMetrics m;
  m.n = y.size();
  const double n = static_cast<double>(m.n);
  double ybar = 0.0, pbar = 0.0;
  for (std::size_t i = 0; i < m.n; ++i) {
    ybar += y[i];
    pbar += yhat[i];
  }
  ybar /= n;
  pbar /= n;
  double ss_res = 0.0, ss_tot = 0.0, ss_p = 0.0, sp = 0.0, abs_sum = 0.0, ape_sum = 0.0, bias = 0.0;
  for (std::size_t i = 0; i < m.n; ++i) {
    const double e = y[i] - yhat[i];
    ss_res += e * e;
    abs_sum += std::abs(e);
    bias += -e;
    ss_tot += (y[i] - ybar) * (y[i] - ybar);
    ss_p += (yhat[i] - pbar) * (yhat[i] - pbar);
    sp += (y[i] - ybar) * (yhat[i] - pbar);
    if (y[i] != 0.0) {
      ape_sum += std::abs(e / y[i]);
      ++m.mape_n;
    }
  }
  if (ss_tot > 0.0)
    m.r2 = 1.0 - ss_res / ss_tot;
  else
    m.r2 = ss_res == 0.0 ? 1.0 : -std::numeric_limits<double>::infinity();
  m.pearson_r2 = (ss_tot > 0.0 && ss_p > 0.0) ? (sp * sp) / (ss_tot * ss_p) : 0.0;
  m.rmse = std::sqrt(ss_res / n);
  m.mae = abs_sum / n;
  m.mape_pct = m.mape_n > 0 ? 100.0 * ape_sum / static_cast<double>(m.mape_n) : 0.0;
  m.mean_bias = bias / n;
  return m;
}

}  // namespace rig::common
