// The compression (bed stiffness) search on synthetic compressive responses with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rig/calibration/compression_search.hpp"

using namespace rig::calibration;

namespace {

// Paper Table 10 compressive force (N) at 500 mm/min (adhesion unused here).
std::vector<CalibrationTarget> table10() {
  return {{"sandy loam", 10, 0.196, 47.269},      {"sandy loam", 15, 1.275, 77.279},
          {"sandy loam", 20, 1.765, 74.141},      {"sandy loam", 25, 1.471, 50.212},
          {"sandy clay loam", 10, 0.098, 47.466}, {"sandy clay loam", 15, 0.785, 76.691},
          {"sandy clay loam", 20, 1.765, 65.119}, {"sandy clay loam", 25, 1.961, 34.423},
          {"loam", 10, 0.098, 39.228},            {"loam", 15, 0.883, 74.337},
          {"loam", 20, 1.765, 72.768},            {"loam", 25, 2.158, 43.347}};
}

// A synthetic bed: each seed resists with c (G / 1 MPa)^p times a fixed per-seed factor
// (CV ~ 12 %), plus a rough term for chaotic packings. The answer for a target F is
// G = 1 MPa (F / (c mean factor))^(1/p). p = 0.8 here, not the search's 0.9: the first step
// is a model, not the truth.
struct SyntheticBed {
  double c_n = 30, p = 0.8, roughness_n = 0.6;
  int calls = 0;
  static constexpr double kBed[10] = {0.91, 1.12, 0.97, 1.05, 0.88, 1.18, 1.02, 0.95, 1.09, 0.83};
  static double mean_factor() {
    double s = 0;
    for (double b : kBed) s += b;
    return s / 10;
  }
  double truth(double f) const { return 1e6 * std::pow(f / (c_n * mean_factor()), 1.0 / p); }
  CompressionEvaluation operator()(const CalibrationTarget&, double g) {
    ++calls;
    CompressionEvaluation e;
    e.seeds = 10;
    double sum = 0, sum2 = 0;
    for (double b : kBed) {
      const double f = c_n * std::pow(g / 1e6, p) * b + roughness_n * std::sin(37e-6 * g);
      sum += f;
      sum2 += f * f;
    }
    e.compressive_mean_n = sum / 10;
    e.compressive_sd_n = std::sqrt((sum2 - 10 * e.compressive_mean_n * e.compressive_mean_n) / 9);
    return e;
  }
};

}  // namespace

TEST(CompressionSearch, RecoversTheStiffnessOfEveryTable10ConditionWithinTolerance) {
  SyntheticBed bed;
  CompressionOptions o;
  o.noise_stop = 0;  // the tolerance alone decides here
  const auto targets = table10();
  const auto fits = compression_search(targets, o, [&](const CalibrationTarget& t, double f) { return bed(t, f); });
  ASSERT_EQ(fits.size(), targets.size());
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const auto& f = fits[i];
    EXPECT_TRUE(f.converged) << targets[i].texture << " " << targets[i].water_content_pct << ": " << f.note;
    EXPECT_LE(std::abs(f.rel_error), o.rel_tol + 1e-12);
    EXPECT_EQ(f.target.texture, targets[i].texture);  // results in the order of the targets
    // The recovered stiffness: within what 5 % of the force (and the roughness) allows on the
    // known power law, (1.05 + 0.6 N / F)^(1/p) - 1 relative.
    const double truth = bed.truth(targets[i].compressive_n);
    const double allowed = std::pow(1.05 + bed.roughness_n / targets[i].compressive_n, 1.0 / bed.p) - 1.0;
    EXPECT_NEAR(f.best.shear_modulus_pa / truth - 1.0, 0.0, allowed) << targets[i].texture << " " << targets[i].water_content_pct;
    EXPECT_LE(f.history.size(), static_cast<std::size_t>(o.max_evaluations_per_condition));
  }
  // Starting from the previous answer makes later conditions cheap: on average fewer than 3.
  EXPECT_LT(bed.calls, 3 * static_cast<int>(targets.size()));
}

TEST(CompressionSearch, ATargetAboveWhatTheBoundGivesEndsAtTheBoundAndSaysSo) {
  SyntheticBed bed;
  CompressionOptions o;
  o.shear_modulus_max_pa = 1e6;  // at most 30 N on average
  const std::vector<CalibrationTarget> t{{"loam", 15, 0.883, 74.337}};
  const auto fits = compression_search(t, o, [&](const CalibrationTarget& c, double f) { return bed(c, f); });
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_FALSE(fits[0].converged);
  EXPECT_DOUBLE_EQ(fits[0].best.shear_modulus_pa, 1e6);
  EXPECT_EQ(fits[0].note, "G at bound");
  EXPECT_LT(fits[0].rel_error, -0.5);
}

TEST(CompressionSearch, StopsWithinTheSeedNoiseWhenTheSeedsCannotResolveTheTolerance) {
  SyntheticBed bed;
  bed.roughness_n = 0;
  CompressionOptions o;
  o.rel_tol = 0;      // unreachable by tolerance...
  o.noise_stop = 1;   // ... but one standard error of a 10-seed mean (~3.5 %) is resolvable
  const std::vector<CalibrationTarget> t{{"sandy loam", 20, 1.765, 74.141}};
  const auto fits = compression_search(t, o, [&](const CalibrationTarget& c, double f) { return bed(c, f); });
  EXPECT_TRUE(fits[0].converged);
  const auto& b = fits[0].best;
  EXPECT_LE(std::abs(b.compressive_mean_n - 74.141), b.compressive_sd_n / std::sqrt(10.0) + 1e-9);
}

TEST(CompressionSearch, RefusesBadBoundsAndTargetsWithoutACompressiveForce) {
  SyntheticBed bed;
  auto eval = [&](const CalibrationTarget& c, double f) { return bed(c, f); };
  CompressionOptions o;
  o.shear_modulus_min_pa = 0;  // a modulus must be > 0
  EXPECT_THROW(compression_search(table10(), o, eval), std::invalid_argument);
  o = CompressionOptions{};
  o.shear_modulus_max_pa = std::nan("");
  EXPECT_THROW(compression_search(table10(), o, eval), std::invalid_argument);
  std::vector<CalibrationTarget> t{{"loam", 15, 0.883, 0.0}};
  try {
    compression_search(t, CompressionOptions{}, eval);
    FAIL() << "a target without a compressive force was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loam"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bed.calls, 0);
}
