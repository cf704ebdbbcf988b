// Quadratic regression against an exact polynomial and a hand computation.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "rig/common/regression.hpp"

using rig::common::fit_quadratic;

TEST(QuadraticRegression, RecoversExactPolynomial) {
  // y = 2 - 3 w + 0.5 w^2 at the paper's water contents.
  const std::vector<double> w{10, 15, 20, 25, 10, 25};
  std::vector<double> y;
  for (double x : w) y.push_back(2.0 - 3.0 * x + 0.5 * x * x);
  const auto f = fit_quadratic(w, y);
  EXPECT_NEAR(f.a, 2.0, 1e-8);
  EXPECT_NEAR(f.b, -3.0, 1e-9);
  EXPECT_NEAR(f.c, 0.5, 1e-11);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_NEAR(f.rmse, 0.0, 1e-9);
  EXPECT_NEAR(f(12.0), 2.0 - 36.0 + 72.0, 1e-8);
}

TEST(QuadraticRegression, HandComputedWithOrthogonalPolynomials) {
  // x = -2..2, y = 4 1 1 2 7. Orthogonal basis 1, x, x^2 - 2:
  // b0 = 15/5 = 3, b1 = Σxy / Σx² = 7/10, b2 = Σ(x²-2)y / Σ(x²-2)² = 17/14, so
  // y = 3 - 2 b2 + b1 x + b2 x² -> a = 4/7, b = 0.7, c = 17/14.
  // SS_tot = 26, SS_reg = 0.49*10 + (17/14)²*14 = 25.542857 -> R² = 0.98241758.
  const std::vector<double> x{-2, -1, 0, 1, 2}, y{4, 1, 1, 2, 7};
  const auto f = fit_quadratic(x, y);
  EXPECT_NEAR(f.a, 4.0 / 7.0, 1e-12);
  EXPECT_NEAR(f.b, 0.7, 1e-12);
  EXPECT_NEAR(f.c, 17.0 / 14.0, 1e-12);
  EXPECT_NEAR(f.r2, (4.9 + 289.0 / 14.0) / 26.0, 1e-12);
}

TEST(QuadraticRegression, RejectsTooFewDistinctPoints) {
  EXPECT_THROW(fit_quadratic(std::vector<double>{1, 1, 2, 2}, std::vector<double>{1, 2, 3, 4}),
               std::invalid_argument);
  EXPECT_THROW(fit_quadratic(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}), std::invalid_argument);
}
