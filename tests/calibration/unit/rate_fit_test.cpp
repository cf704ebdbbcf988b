// fit_rate_exponent / pool_rate_exponents: β recovered from the compression fitted at two
// speeds, its bootstrap interval covering the truth as often as it says, and the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rig/calibration/rate_fit.hpp"

namespace rig::calibration {
namespace {

// A synthetic twin: bed s has its own strength b_s (lognormal, CV ≈ 40 % as the 10 mm beds),
// the same at every speed (common beds); its compressive peak at G is b_s (G / 1 MPa)^p. The
// compression search at speed v finds the G whose seed mean matches the measured F(v) =
// F_500 (v / 500)^(p β): the truth of the rate law on the stiffness, β.
struct SyntheticCondition {
  double p = 0.9, beta = 0.3, f500 = 80.0;
  std::vector<double> strength;
  explicit SyntheticCondition(std::uint64_t seed, std::size_t beds = 10, double cv = 0.4) {
    std::mt19937_64 rng(seed);
    std::lognormal_distribution<double> ln(0.0, std::sqrt(std::log(1 + cv * cv)));
    for (std::size_t i = 0; i < beds; ++i) strength.push_back(40.0 * ln(rng));
  }
  SpeedCompression at(double v) const {
    const double measured = f500 * std::pow(v / 500.0, p * beta);
    double mean_b = 0;
    for (double b : strength) mean_b += b;
    mean_b /= static_cast<double>(strength.size());
    const double g = 1e6 * std::pow(measured / mean_b, 1.0 / p);  // the search's exact answer
    SpeedCompression s{v, g, {}, measured};
    for (double b : strength) s.compressive_n.push_back(b * std::pow(g / 1e6, p));
    return s;
  }
};

TEST(RateFit, RecoversTheExponentOfTwoSpeedsExactlyOnCommonBeds) {
  for (double beta : {0.0, 0.15, 0.3, 0.6}) {
    SyntheticCondition c(7);
    c.beta = beta;
    const SpeedCompression s[] = {c.at(50), c.at(500)};
    const RateFit f = fit_rate_exponent(s, c.p);
    EXPECT_NEAR(f.exponent, beta, 1e-9);
    EXPECT_EQ(f.seeds, 10u);
    // Common beds: a bed's strength cancels between the speeds, so β has no seed noise here.
    EXPECT_LT(f.se, 1e-9) << beta;
  }
}

// With a bed whose response to the speed differs seed by seed (a seed-level interaction, the
// real twin's case: the beds rearrange differently at another G), the bootstrap interval
// covers the true β in about 95 % of conditions.
TEST(RateFit, BootstrapIntervalCoversTheTruthAtItsStatedRate) {
  int covered = 0, trials = 200;
  double se_sum = 0;
  for (int t = 0; t < trials; ++t) {
    SyntheticCondition c(100 + static_cast<std::uint64_t>(t));
    std::mt19937_64 rng(9000 + static_cast<std::uint64_t>(t));
    std::normal_distribution<double> jitter(0.0, 0.15);  // 15 % per bed, independent per speed
    SpeedCompression slow = c.at(50), fast = c.at(500);
    for (auto* s : {&slow, &fast}) {
      double mean = 0;
      for (double& f : s->compressive_n) { f *= std::exp(jitter(rng)); mean += f; }
      mean /= static_cast<double>(s->compressive_n.size());
      s->shear_modulus_pa *= std::pow(s->measured_n / mean, 1.0 / c.p);  // refit to the measured mean
      for (double& f : s->compressive_n) f *= s->measured_n / mean;
    }
    const SpeedCompression s[] = {slow, fast};
    const RateFit f = fit_rate_exponent(s, c.p, 1 + static_cast<std::uint64_t>(t), 1000);
    se_sum += f.se;
    if (f.ci_low <= c.beta && c.beta <= f.ci_high) ++covered;
  }
  // 95 % nominal; a percentile bootstrap of 10 seeds runs a little narrow: at least 85 %.
  EXPECT_GE(covered, 170) << covered << " of " << trials;
  EXPECT_LE(covered, 199);  // the interval is not vacuous
  // Its width says what the seeds' noise is: 15 % per bed and speed over 10 beds is ~4.7 %
  // per seed mean, so SE(ln G) ≈ 0.047 / 0.9 per speed and SE(β) ≈ 0.074 / ln 10 ≈ 0.032.
  EXPECT_NEAR(se_sum / trials, 0.032, 0.008);
}

TEST(RateFit, ExponentIsBoundedAndTheNoteSaysWhy) {
  SyntheticCondition c(3);
  c.beta = -0.2;  // compression falling with speed
  const SpeedCompression falling[] = {c.at(50), c.at(500)};
  const RateFit f = fit_rate_exponent(falling, c.p);
  EXPECT_EQ(f.exponent, 0.0);
  EXPECT_NEAR(f.raw_exponent, -0.2, 1e-9);
  EXPECT_NE(f.note.find("falls with speed"), std::string::npos);
  const SpeedCompression one[] = {c.at(500)};
  EXPECT_THROW(fit_rate_exponent(one, 0.9), std::invalid_argument);
  const SpeedCompression same[] = {c.at(500), c.at(500)};
  EXPECT_THROW(fit_rate_exponent(same, 0.9), std::invalid_argument);
}

TEST(RateFit, PoolingIsTheRandomEffectsMeanWithTheSpreadBetweenConditions) {
  std::vector<RateFit> fits(3);
  fits[0].exponent = 0.2; fits[0].se = 0.05;
  fits[1].exponent = 0.4; fits[1].se = 0.05;
  fits[2].exponent = 0.3; fits[2].se = 0.10;
  const PooledRate p = pool_rate_exponents(fits);
  // Fixed-effect weights 400, 400, 100: mean 0.3, Q = 400·0.01·2 = 8 over k − 1 = 2, so
  // τ² = (8 − 2) / (900 − 330000/900) = 0.01125; weights 1/(0.0025 + τ²) twice, 1/(0.01 + τ²).
  const double tau2 = 6.0 / (900.0 - 330000.0 / 900.0);
  const double w1 = 1 / (0.0025 + tau2), w3 = 1 / (0.01 + tau2);
  EXPECT_NEAR(p.exponent, 0.3, 1e-12);
  EXPECT_NEAR(p.se, std::sqrt(1.0 / (2 * w1 + w3)), 1e-12);
  EXPECT_NEAR(p.between_sd, std::sqrt(tau2), 1e-12);
  EXPECT_NEAR(p.ci_low, 0.3 - 1.96 * p.se, 1e-12);
  EXPECT_EQ(p.conditions, 3u);
  // Conditions that agree within their noise: τ = 0, the fixed-effect mean and SE.
  fits[0].exponent = 0.29; fits[1].exponent = 0.31;
  const PooledRate q = pool_rate_exponents(fits);
  EXPECT_EQ(q.between_sd, 0.0);
  EXPECT_NEAR(q.se, std::sqrt(1.0 / 900.0), 1e-12);
}

}  // namespace
}  // namespace rig::calibration
