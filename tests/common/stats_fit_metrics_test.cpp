// R², RMSE, MAE, MAPE against values computed by hand (shown in each test).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rig/common/fit_metrics.hpp"

using rig::common::fit_metrics;

TEST(FitMetrics, HandComputedFourPoints) {
  // y = 1 2 3 4, yhat = 1.1 1.9 3.2 3.8: errors -0.1 0.1 -0.2 0.2.
  // SS_res = 0.10, SS_tot = 5 -> R² = 0.98; RMSE = sqrt(0.1/4) = 0.158113883;
  // MAE = 0.6/4 = 0.15; MAPE = 100/4 (0.1 + 0.05 + 0.0666667 + 0.05) = 6.6666667 %;
  // Pearson: Sxy = 4.7, Syy = 4.5 -> r² = 22.09 / 22.5 = 0.98177778.
  const std::vector<double> y{1, 2, 3, 4}, p{1.1, 1.9, 3.2, 3.8};
  const auto m = fit_metrics(y, p);
  EXPECT_EQ(m.n, 4u);
  EXPECT_NEAR(m.r2, 0.98, 1e-12);
  EXPECT_NEAR(m.rmse, 0.158113883008419, 1e-12);
  EXPECT_NEAR(m.mae, 0.15, 1e-12);
  EXPECT_NEAR(m.mape_pct, 20.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.pearson_r2, 22.09 / 22.5, 1e-12);
  EXPECT_NEAR(m.mean_bias, 0.0, 1e-12);
}

TEST(FitMetrics, ConstantBiasLowersR2ButNotCorrelation) {
  // yhat = y + 1: SS_res = 4, SS_tot = 5 -> R² = 0.2; the squared correlation stays 1.
  const std::vector<double> y{1, 2, 3, 4}, p{2, 3, 4, 5};
  const auto m = fit_metrics(y, p);
  EXPECT_NEAR(m.r2, 0.2, 1e-12);
  EXPECT_NEAR(m.pearson_r2, 1.0, 1e-12);
  EXPECT_NEAR(m.rmse, 1.0, 1e-12);
  EXPECT_NEAR(m.mean_bias, 1.0, 1e-12);
}

TEST(FitMetrics, ZeroMeasurementsAreLeftOutOfMape) {
  // y = 0 2, yhat = 1 3: only the second point counts, |1/2| -> 50 %.
  const std::vector<double> y{0, 2}, p{1, 3};
  const auto m = fit_metrics(y, p);
  EXPECT_EQ(m.mape_n, 1u);
  EXPECT_NEAR(m.mape_pct, 50.0, 1e-12);
}

TEST(FitMetrics, RejectsMismatchedOrEmpty) {
  const std::vector<double> a{1, 2}, b{1};
  EXPECT_THROW(fit_metrics(a, b), std::invalid_argument);
  EXPECT_THROW(fit_metrics(std::vector<double>{}, std::vector<double>{}), std::invalid_argument);
}
