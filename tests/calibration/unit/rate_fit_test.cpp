// fit_rate_exponent / pool_rate_exponents: β recovered from the compression measured at two
// or more speeds against the twin's seed mean at the reference, its bootstrap interval
// covering the truth as often as it says, and the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rig/calibration/rate_fit.hpp"

namespace rig::calibration {
namespace {

// A synthetic twin: bed s has its compressive peak b_s at the reference (lognormal, CV ≈ 40 %
// as the 10 mm beds). The soil's truth: F(v) = μ (v / 500)^β, μ the twin's expected peak.
struct SyntheticCondition {
  double beta = 0.3, mu = 80.0;
  std::vector<double> peaks;
  SyntheticCondition(std::uint64_t seed, std::size_t beds = 10, double cv = 0.4) {
    std::mt19937_64 rng(seed);
    const double s = std::sqrt(std::log(1 + cv * cv));
    std::lognormal_distribution<double> ln(std::log(mu) - 0.5 * s * s, s);  // mean μ
    for (std::size_t i = 0; i < beds; ++i) peaks.push_back(ln(rng));
  }
  double mean() const {
    double m = 0;
    for (double b : peaks) m += b;
    return m / static_cast<double>(peaks.size());
  }
  MeasuredCompression at(double v, double level) const { return {v, level * std::pow(v / 500.0, beta)}; }
};

TEST(RateFit, RecoversTheExponentExactlyWhenTheTwinMatchesTheReference) {
  for (double beta : {0.0, 0.15, 0.3, 0.6}) {
    SyntheticCondition c(7);
    c.beta = beta;
    // Measured at the twin's own seed mean: β exactly, at one further speed or two.
    const MeasuredCompression one[] = {c.at(50, c.mean())};
    const RateFit f = fit_rate_exponent(500, c.peaks, one);
    EXPECT_NEAR(f.exponent, beta, 1e-12);
    EXPECT_EQ(f.seeds, 10u);
    const MeasuredCompression two[] = {c.at(50, c.mean()), c.at(150, c.mean())};
    EXPECT_NEAR(fit_rate_exponent(500, c.peaks, two).exponent, beta, 1e-12);
    // Its noise is the seed mean's: SE(ln F̄) / ln 10 at 50 against 500 mm/min.
    double ss = 0;
    for (double b : c.peaks) ss += (b - c.mean()) * (b - c.mean());
    const double se_ln_mean = std::sqrt(ss / 9.0 / 10.0) / c.mean();
    EXPECT_NEAR(f.se, se_ln_mean / std::log(10.0), 0.25 * se_ln_mean / std::log(10.0)) << beta;
  }
}

// The measured peaks are the soil's truth; the twin's seed mean misses μ by its noise. The
// bootstrap interval over the beds covers the true β in about 95 % of conditions.
TEST(RateFit, BootstrapIntervalCoversTheTruthAtItsStatedRate) {
  int covered = 0, trials = 200;
  double se_sum = 0;
  for (int t = 0; t < trials; ++t) {
    SyntheticCondition c(100 + static_cast<std::uint64_t>(t));
    const MeasuredCompression slow[] = {c.at(50, c.mu)};
    const RateFit f = fit_rate_exponent(500, c.peaks, slow, 1 + static_cast<std::uint64_t>(t), 1000);
    se_sum += f.se;
    if (f.ci_low <= c.beta && c.beta <= f.ci_high) ++covered;
  }
  // 95 % nominal; a percentile bootstrap of 10 lognormal seeds runs a little narrow: at least 85 %.
  EXPECT_GE(covered, 170) << covered << " of " << trials;
  EXPECT_LE(covered, 199);  // the interval is not vacuous
  // Its width says what the seeds' noise is: CV 40 % over 10 beds is ~12.6 % on the seed mean,
  // so SE(β) ≈ 0.126 / ln 10 ≈ 0.055 (a bootstrap SD of 10 seeds is √(9/10) of that).
  EXPECT_NEAR(se_sum / trials, 0.052, 0.010);
}

TEST(RateFit, ExponentIsBoundedAndTheNoteSaysWhy) {
  SyntheticCondition c(3);
  c.beta = -0.2;  // compression falling with speed
  const MeasuredCompression falling[] = {c.at(50, c.mean())};
  const RateFit f = fit_rate_exponent(500, c.peaks, falling);
  EXPECT_EQ(f.exponent, 0.0);
  EXPECT_NEAR(f.raw_exponent, -0.2, 1e-9);
  EXPECT_NE(f.note.find("falls with speed"), std::string::npos);
  c.beta = 1.4;
  const MeasuredCompression steep[] = {c.at(50, c.mean())};
  const RateFit g = fit_rate_exponent(500, c.peaks, steep);
  EXPECT_EQ(g.exponent, kMaxRateExponent);
  EXPECT_NE(g.note.find("faster than the speed"), std::string::npos);
  // Few seeds are flagged.
  const std::vector<double> three(c.peaks.begin(), c.peaks.begin() + 3);
  EXPECT_NE(fit_rate_exponent(500, three, falling).note.find("fewer than 5 seeds"), std::string::npos);
  EXPECT_THROW(fit_rate_exponent(500, c.peaks, {}), std::invalid_argument);
  const MeasuredCompression same[] = {c.at(500, c.mean())};
  EXPECT_THROW(fit_rate_exponent(500, c.peaks, same), std::invalid_argument);
  const MeasuredCompression zero[] = {{50, 0.0}};
  EXPECT_THROW(fit_rate_exponent(500, c.peaks, zero), std::invalid_argument);
  EXPECT_THROW(fit_rate_exponent(500, {}, falling), std::invalid_argument);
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
