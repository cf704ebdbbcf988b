#include <gtest/gtest.h>

#include "rig/common/analysis.hpp"

using namespace rig::common;

namespace {
// Closed-form curve: F = 2 z during penetration 0..30 mm, F = -(1 - |z-15|/15) during
// extraction (peak tension 1 N at 15 mm).
Curve synthetic() {
  Curve c;
  for (int i = 0; i <= 300; ++i) c.push_back({i * 0.01, i * 0.1, 2.0 * i * 0.1, Phase::penetration});
  for (int i = 300; i >= 0; --i) {
    double z = i * 0.1;
    c.push_back({10.0 + (300 - i), z, -(1.0 - std::abs(z - 15.0) / 15.0), Phase::extraction});
  }
  return c;
}
}  // namespace

TEST(Analysis, PeaksAndTheirDisplacement) {
  auto r = analyse(synthetic());
  EXPECT_TRUE(r.has_penetration);
  EXPECT_TRUE(r.has_extraction);
  EXPECT_NEAR(r.compressive_n, 60.0, 1e-12);
  EXPECT_NEAR(r.compressive_at_mm, 30.0, 1e-12);
  EXPECT_NEAR(r.adhesive_n, 1.0, 1e-12);
  EXPECT_NEAR(r.adhesive_at_mm, 15.0, 1e-9);
}

TEST(Analysis, WorkMatchesIntegrals) {
  auto r = analyse(synthetic());
  // Penetration: int_0^30 2z dz = 900 N mm = 0.9 J (trapezoid exact for linear F).
  EXPECT_NEAR(r.penetration_work_j, 0.9, 1e-12);
  // Extraction: triangle of height 1 N and base 30 mm = 15 N mm = 0.015 J, positive.
  EXPECT_NEAR(r.extraction_work_j, 0.015, 1e-12);
}

TEST(Analysis, NoTensionMeansZeroAdhesion) {
  Curve c{{0, 0, 1, Phase::penetration}, {1, 1, 5, Phase::penetration}, {2, 1, 0.5, Phase::extraction},
          {3, 0, 0.1, Phase::extraction}};
  auto r = analyse(c);
  EXPECT_DOUBLE_EQ(r.adhesive_n, 0.0);
  EXPECT_DOUBLE_EQ(r.compressive_n, 5.0);
}

TEST(Analysis, IgnoresApproachAndReturn) {
  Curve c{{0, -5, 100, Phase::approach}, {1, 0, 1, Phase::penetration}, {2, 0, -0.3, Phase::extraction},
          {3, -5, -50, Phase::return_home}};
  auto r = analyse(c);
  EXPECT_DOUBLE_EQ(r.compressive_n, 1.0);
  EXPECT_DOUBLE_EQ(r.adhesive_n, 0.3);
}

TEST(Analysis, AdhesionWithinTravelIsThePeakOverThatMuchExtraction) {
  // synthetic(): tension 1 - |z - 15|/15 during extraction from 30 mm, peak 1 N at 15 mm.
  const Curve c = synthetic();
  EXPECT_NEAR(adhesive_within_travel(c, 30.0, 5.0), 1.0 - 10.0 / 15.0, 1e-12);  // at z = 25 mm
  EXPECT_NEAR(adhesive_within_travel(c, 30.0, 15.0), 1.0, 1e-12);
  EXPECT_NEAR(adhesive_within_travel(c, 30.0, 30.0), analyse(c).adhesive_n, 1e-12);
  EXPECT_EQ(adhesive_within_travel(c, 30.0, -1.0), 0.0);  // no sample within: no tension
}

TEST(Analysis, EmptyCurve) {
  auto r = analyse({});
  EXPECT_FALSE(r.has_penetration);
  EXPECT_FALSE(r.has_extraction);
  EXPECT_EQ(r.n_samples, 0u);
}

TEST(Decimate, KeepsPeaksAndEnds) {
  auto c = synthetic();
  auto d = decimate(c, 40);
  EXPECT_LE(d.size(), 40u);
  auto full = analyse(c), dec = analyse(d);
  EXPECT_DOUBLE_EQ(full.compressive_n, dec.compressive_n);
  EXPECT_DOUBLE_EQ(full.adhesive_n, dec.adhesive_n);
  EXPECT_DOUBLE_EQ(d.front().t_s, c.front().t_s);
  EXPECT_DOUBLE_EQ(d.back().t_s, c.back().t_s);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LT(d[i - 1].t_s, d[i].t_s);
}
