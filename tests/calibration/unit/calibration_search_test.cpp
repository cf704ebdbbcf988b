// The calibration search on cheap synthetic objectives with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "rig/calibration/calibration_search.hpp"

using namespace rig::calibration;

namespace {

// Paper Table 10 adhesion (N) per texture and water content.
std::vector<CalibrationTarget> table10() {
  return {{"sandy loam", 10, 0.196}, {"sandy loam", 15, 1.275}, {"sandy loam", 20, 1.765},
          {"sandy loam", 25, 1.471}, {"sandy clay loam", 10, 0.098}, {"sandy clay loam", 15, 0.785},
          {"sandy clay loam", 20, 1.765}, {"sandy clay loam", 25, 1.961}, {"loam", 10, 0.098},
          {"loam", 15, 0.883}, {"loam", 20, 1.765}, {"loam", 25, 2.158}};
}

// A synthetic "twin": each seed's adhesion is 10 |f0| (0.5 + Δγ) times a fixed per-seed
// factor (the bed), plus a small rough term standing for chaotic packing effects. The
// same seeds are used at every point (common random numbers), as the real driver does.
struct Synthetic {
  int calls = 0;
  double roughness_n = 0.004;
  Evaluation operator()(const CalibrationTarget&, double dg, double f0) {
    ++calls;
    static const double bed[10] = {0.91, 1.12, 0.97, 1.05, 0.88, 1.18, 1.02, 0.95, 1.09, 0.83};
    Evaluation e;
    e.seeds = 10;
    double sum = 0, sum2 = 0;
    for (double b : bed) {
      const double a = 10 * std::abs(f0) * (0.5 + dg) * b + roughness_n * std::sin(2000 * std::abs(f0) + 7 * dg);
      sum += a;
      sum2 += a * a;
    }
    e.adhesive_mean_n = sum / 10;
    e.adhesive_sd_n = std::sqrt((sum2 - 10 * e.adhesive_mean_n * e.adhesive_mean_n) / 9);
    return e;
  }
};

void expect_monotone(const std::vector<CalibrationTarget>& t, const SearchResult& r) {
  std::map<std::string, std::map<double, double>> dg;
  for (std::size_t i = 0; i < t.size(); ++i) dg[t[i].texture][t[i].water_content_pct] = r.fits[i].best.surface_energy_j_m2;
  for (const auto& [tex, by_w] : dg) {
    double prev = -1;
    for (const auto& [w, v] : by_w) {
      EXPECT_GE(v, prev - 1e-12) << tex << " at " << w << " %: surface energy decreased";
      prev = v;
    }
  }
}

}  // namespace

TEST(CalibrationSearch, IsotonicRegressionPoolsViolators) {
  const auto r = isotonic_non_decreasing({1, 3, 2, 4});
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r[1], 2.5);
  EXPECT_DOUBLE_EQ(r[2], 2.5);
  const auto s = isotonic_non_decreasing({5, 4, 3});
  EXPECT_DOUBLE_EQ(s[0], 4.0);
  EXPECT_DOUBLE_EQ(s[2], 4.0);
}

TEST(CalibrationSearch, TrendIsMonotoneAndWithinBounds) {
  const auto t = table10();
  SearchBounds b;
  const auto dg = surface_energy_trend(t, b);
  // sandy loam 20 and 25 % are pooled (1.765 > 1.471): equal, not decreasing.
  EXPECT_DOUBLE_EQ(dg[2], dg[3]);
  // The largest measured adhesion (loam 25 %) maps to the upper bound.
  EXPECT_DOUBLE_EQ(dg[11], 1.0);
  for (double v : dg) {
    EXPECT_GE(v, 0.1);
    EXPECT_LE(v, 1.0);
  }
}

TEST(CalibrationSearch, ConvergesOnTable10WithFewEvaluations) {
  const auto t = table10();
  Synthetic twin;
  SearchOptions o;
  // The search itself, to 2 % everywhere: no absolute floor, no noise stop (tested below).
  o.abs_tol_n = 0;
  o.noise_stop = 0;
  int progress_calls = 0;
  const auto r = calibrate_search(t, o, std::ref(twin), [&](const ConditionFit&, const Evaluation&) { ++progress_calls; });
  ASSERT_EQ(r.fits.size(), t.size());
  EXPECT_EQ(r.evaluations, static_cast<std::size_t>(twin.calls));
  EXPECT_EQ(progress_calls, twin.calls);
  EXPECT_EQ(r.simulations, 10u * twin.calls);
  // Few simulations: the proportional first guess carried over between conditions lands
  // close; at most 3 evaluations per condition on average here.
  EXPECT_LE(r.evaluations, 36u);
  double obj = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto& f = r.fits[i];
    EXPECT_TRUE(f.converged) << t[i].texture << " " << t[i].water_content_pct << ": " << f.note;
    EXPECT_LE(std::abs(f.rel_error), 0.02 + 1e-12) << t[i].texture << " " << t[i].water_content_pct;
    EXPECT_LE(f.history.size(), 6u);
    EXPECT_GE(f.best.pull_off_force_n, o.bounds.pull_off_min_n);
    EXPECT_LE(f.best.pull_off_force_n, o.bounds.pull_off_max_n);
    EXPECT_GE(f.best.surface_energy_j_m2, o.bounds.surface_energy_min_j_m2);
    EXPECT_LE(f.best.surface_energy_j_m2, o.bounds.surface_energy_max_j_m2);
    obj += f.rel_error * f.rel_error;
  }
  EXPECT_NEAR(r.objective, obj, 1e-12);
  expect_monotone(t, r);
}

// A twin whose seed-mean adhesion is exactly slope × |f0| with the given SD over `seeds`.
struct Linear {
  double slope, sd_rel;
  std::size_t seeds;
  int calls = 0;
  Evaluation operator()(const CalibrationTarget&, double, double f0) {
    ++calls;
    Evaluation e;
    e.seeds = seeds;
    e.adhesive_mean_n = slope * std::abs(f0);
    e.adhesive_sd_n = sd_rel * e.adhesive_mean_n;
    return e;
  }
};

TEST(CalibrationSearch, StopsAtWhatTheSeedsOrTheIndicatorCanResolve) {
  // The first guess |f0| = A / 2.5 lands 3 % high on a twin of slope 2.5 x 1.03.
  SearchOptions o;
  o.bounds.pull_off_min_n = -1.5;
  o.initial_adhesion_per_pull_off = 2.5;
  const std::vector<CalibrationTarget> one{{"loam", 20, 1.765}};
  // Ten seeds with SE = 0.2 / sqrt(10) = 6.3 % of the mean: a 3 % error is within one SE,
  // so the first evaluation is the answer.
  Linear ten{2.5 * 1.03, 0.2, 10};
  const auto r10 = calibrate_search(one, o, std::ref(ten));
  EXPECT_EQ(ten.calls, 1);
  EXPECT_TRUE(r10.fits[0].converged);
  EXPECT_NEAR(r10.fits[0].rel_error, 0.03, 1e-9);
  // Two seeds: the same SD is not trusted (noise_stop_min_seeds 5); the search steps on
  // to the proportional model's root, which is exact here.
  Linear two{2.5 * 1.03, 0.2, 2};
  const auto r2 = calibrate_search(one, o, std::ref(two));
  EXPECT_EQ(two.calls, 2);
  EXPECT_NEAR(r2.fits[0].rel_error, 0.0, 1e-9);
  // A 0.098 N target 7 % high is 0.007 N off: within the 0.01 N floor, done at once ...
  const std::vector<CalibrationTarget> small{{"loam", 10, 0.098}};
  Linear near{2.5 * 1.07, 0.0, 2};
  const auto rs = calibrate_search(small, o, std::ref(near));
  EXPECT_EQ(near.calls, 1);
  EXPECT_TRUE(rs.fits[0].converged);
  // ... and without the floor it is chased to 2 %.
  o.abs_tol_n = 0;
  Linear chased{2.5 * 1.07, 0.0, 2};
  calibrate_search(small, o, std::ref(chased));
  EXPECT_EQ(chased.calls, 2);
}

TEST(CalibrationSearch, RaisesSurfaceEnergyWhenPullOffBoundIsReachedAndKeepsOrder) {
  // Texture "a": 20 % needs more adhesion than |f0| <= 0.15 N gives at the trend's Δγ,
  // so Δγ must rise (to 0.9 with A = 10|f0|(0.3 + Δγ)); 25 % then may not go below it.
  // Texture "b" at 20 % is out of reach even at both upper bounds.
  const std::vector<CalibrationTarget> t{{"a", 10, 0.2}, {"a", 20, 1.8}, {"a", 25, 1.0},
                                         {"b", 10, 0.4}, {"b", 20, 4.0}};
  int calls = 0;
  auto twin = [&](const CalibrationTarget&, double dg, double f0) {
    ++calls;
    Evaluation e;
    e.seeds = 4;
    e.adhesive_mean_n = 10 * std::abs(f0) * (0.3 + dg);
    e.adhesive_sd_n = 0.0;
    return e;
  };
  SearchOptions o;
  o.max_evaluations_per_condition = 8;
  const auto r = calibrate_search(t, o, twin);
  EXPECT_EQ(r.simulations, 4u * calls);
  const auto& a20 = r.fits[1];
  EXPECT_TRUE(a20.converged) << a20.note;
  EXPECT_DOUBLE_EQ(a20.best.pull_off_force_n, -0.15);
  EXPECT_NEAR(a20.best.surface_energy_j_m2, 0.9, 0.9 * 0.03);
  const auto& a25 = r.fits[2];
  EXPECT_TRUE(a25.converged) << a25.note;
  EXPECT_GE(a25.best.surface_energy_j_m2, a20.best.surface_energy_j_m2);
  const auto& b20 = r.fits[4];
  EXPECT_FALSE(b20.converged);
  EXPECT_NE(b20.note.find("bounds"), std::string::npos) << b20.note;
  EXPECT_DOUBLE_EQ(b20.best.pull_off_force_n, -0.15);
  EXPECT_DOUBLE_EQ(b20.best.surface_energy_j_m2, 1.0);
  expect_monotone(t, r);
  for (const auto& f : r.fits) EXPECT_LE(f.history.size(), 8u);
}

TEST(CalibrationSearch, RejectsBadBoundsAndTargets) {
  Synthetic twin;
  SearchOptions o;
  o.bounds.pull_off_max_n = 0.01;  // f0 must be tensile (< 0)
  EXPECT_THROW(calibrate_search(table10(), o, std::ref(twin)), std::invalid_argument);
  SearchOptions p;
  p.bounds.surface_energy_min_j_m2 = 2.0;
  EXPECT_THROW(calibrate_search(table10(), p, std::ref(twin)), std::invalid_argument);
  EXPECT_THROW(calibrate_search({{"x", 10, 0.0}}, SearchOptions{}, std::ref(twin)), std::invalid_argument);
  EXPECT_EQ(twin.calls, 0);
}

TEST(CalibrationSearch, RoughNonMonotoneResponseIsBracketedNotAbandoned) {
  // What the twin does with two seeds: adhesion grows with |f0| overall but jumps ±15 %
  // from one f0 to the next (chaotic packings), so a local secant can point backwards.
  // The search must bracket and bisect instead of stopping, and end within 5 %.
  const std::vector<CalibrationTarget> t{{"sandy loam", 15, 1.275}, {"sandy loam", 20, 1.765}};
  int calls = 0;
  auto twin = [&](const CalibrationTarget&, double dg, double f0) {
    ++calls;
    Evaluation e;
    e.seeds = 2;
    const double x = std::abs(f0);
    e.adhesive_mean_n = 4.0 * x * (1.0 + 0.15 * std::sin(3.0e4 * x)) * (0.8 + 0.2 * dg);
    e.adhesive_sd_n = 0.0;  // no noise stop: only the tolerance ends a condition early
    return e;
  };
  SearchOptions o;
  o.bounds.pull_off_min_n = -1.0;
  o.rel_tol = 0.03;
  const auto r = calibrate_search(t, o, twin);
  for (const auto& f : r.fits) {
    EXPECT_LE(std::abs(f.rel_error), 0.05) << f.target.water_content_pct << ": " << f.note;
    EXPECT_EQ(f.note.find("no progress"), std::string::npos) << f.note;
  }
  EXPECT_EQ(r.evaluations, static_cast<std::size_t>(calls));
}
