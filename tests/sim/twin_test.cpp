// Beds and replays on a small bed: density tuning, containment, determinism, decimation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "curve_recorder.hpp"
#include "rig/common/analysis.hpp"
#include "rig/sim/state.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {

using testing::small_method;
using testing::small_params;
using testing::small_specimen;

TEST(Bed, ReachesTheSpecimenHeightAndBulkDensity) {
  const auto spec = small_specimen();
  const Bed bed = settle_bed(small_params(), spec, 7);
  // ±2 % bulk density (Table 9's procedure); height within one particle radius.
  EXPECT_LE(std::abs(bed.bulk_density_error_pct), 2.0);
  EXPECT_NEAR(bed.bulk_density_g_cm3, spec.dry_bulk_density_g_cm3(), 0.02 * spec.dry_bulk_density_g_cm3());
  EXPECT_NEAR(bed.height_mm, spec.height_mm, 2.5);
  EXPECT_GT(bed.particle_count, 50u);
  // Mass consistency: particle mass × count / (area × height) is the bulk density.
  const double area_cm2 = std::numbers::pi * 1.5 * 1.5;
  EXPECT_NEAR(bed.particle_mass_kg * 1000 * bed.particle_count / (area_cm2 * bed.height_mm / 10),
              bed.bulk_density_g_cm3, 1e-3);
}

TEST(Bed, FrictionlessSettlingPacksDenserAtTheSameHeightAndBulkDensity) {
  // Without friction, rolling friction and adhesion while settling the spheres slide into a
  // denser pack (a tamped specimen); the bed still meets the specimen's height and bulk
  // density, with more and lighter particles. Same seeds, so the difference is the settling's.
  const auto spec = small_specimen();
  auto dense = small_params();
  dense.bed.frictionless_settling = true;
  for (std::uint64_t seed : {7u, 8u}) {
    const Bed loose = settle_bed(small_params(), spec, seed);
    const Bed tamped = settle_bed(dense, spec, seed);
    EXPECT_LE(std::abs(tamped.bulk_density_error_pct), 2.0);
    EXPECT_NEAR(tamped.height_mm, spec.height_mm, 2.5);
    // A random loose pack of frictional spheres is about 0.55, a frictionless random dense
    // pack about 0.64 (lower in a narrow container: wall layers). Expect at least +0.04.
    EXPECT_GT(tamped.solid_fraction, loose.solid_fraction + 0.04) << "seed " << seed;
    EXPECT_GT(tamped.particle_count, loose.particle_count);
    EXPECT_LT(tamped.particle_density_kg_m3, loose.particle_density_kg_m3);
    // The solid fraction is the particles' volume over the bed's: bulk = ρ_p φ.
    EXPECT_NEAR(tamped.bulk_density_g_cm3, tamped.particle_density_kg_m3 / 1000 * tamped.solid_fraction, 1e-6);
  }
}

TEST(Replay, NoParticleLeavesTheContainerAndTheCurveIsAnalysed) {
  auto p = small_params();
  p.replay.extraction_speedup = 50;  // fast test (the speed-up is not validated: speedup_slow.cpp)
  p.replay.allow_unvalidated_speedup = true;
  p.replay.end_when_free_mm = 0;  // run the whole stroke (the early end: extraction_end_test.cpp)
  const auto spec = small_specimen();
  const Bed bed = settle_bed(p, spec, 3);
  const TwinRun r = run_on_bed(bed, p, small_method());
  const double rc = 0.015;
  // run_on_bed throws if a particle left; check the bed too.
  const auto& P = bed.state->p;
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_GE(P.z[i], 0.0);
    EXPECT_LE(std::hypot(P.x[i], P.y[i]), rc);
  }
  ASSERT_GT(r.curve.size(), 10u);
  EXPECT_TRUE(r.peaks.has_penetration);
  EXPECT_TRUE(r.peaks.has_extraction);
  EXPECT_GT(r.peaks.compressive_n, 0.0);
  EXPECT_NEAR(r.peaks.compressive_at_mm, 5.0, 2.5);
  EXPECT_NE(r.metadata_json.find("\"build_id\""), std::string::npos);
  EXPECT_NE(r.metadata_json.find("\"seed\":3"), std::string::npos);
  // The curve's last point is back at the contact point.
  EXPECT_NEAR(r.curve.back().displacement_mm, 0.0, 0.01);
}

bool same_bytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Determinism, SameSeedSameBytesAndThreadCountDoesNotMatter) {
  auto p = small_params();
  p.replay.extraction_speedup = 100;
  p.replay.allow_unvalidated_speedup = true;
  const auto spec = small_specimen();
  const std::uint64_t seeds[] = {11, 12};
  const auto one = run_seeds(p, small_method(3.0), spec, seeds, 1);
  const auto two = run_seeds(p, small_method(3.0), spec, seeds, 2);
  ASSERT_EQ(one.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(same_bytes(one[k].bed.state->p.x, two[k].bed.state->p.x));
    EXPECT_TRUE(same_bytes(one[k].bed.state->p.z, two[k].bed.state->p.z));
    ASSERT_EQ(one[k].curve.size(), two[k].curve.size());
    for (std::size_t i = 0; i < one[k].curve.size(); ++i)
      ASSERT_EQ(std::memcmp(&one[k].curve[i].force_n, &two[k].curve[i].force_n, sizeof(double)), 0);
  }
  // Different seeds, different beds.
  EXPECT_FALSE(same_bytes(one[0].bed.state->p.x, one[1].bed.state->p.x));
}

TEST(CurveRecorder, KeepsThePeaksOfEveryPhase) {
  detail::CurveRecorder rec;
  common::Curve full;
  for (int k = 0; k < 100000; ++k) {
    const bool pen = k < 30000;
    const double t = k * 1e-3;
    const double f = pen ? 10 * std::sin(k * 1e-3) + std::sin(k * 0.37) : -std::sin(k * 1e-4) + 0.3 * std::cos(k * 0.91);
    common::CurveSample s{t, pen ? t : 60 - t, f, pen ? common::Phase::penetration : common::Phase::extraction};
    full.push_back(s);
    rec.set_bucket(pen ? 300 : 700);
    rec.push(s);
  }
  const auto dec = rec.finish();
  EXPECT_LT(dec.size(), 1000u);
  const auto a = common::analyse(full), b = common::analyse(dec);
  EXPECT_EQ(a.compressive_n, b.compressive_n);
  EXPECT_EQ(a.compressive_at_mm, b.compressive_at_mm);
  EXPECT_EQ(a.adhesive_n, b.adhesive_n);
  EXPECT_EQ(a.adhesive_at_mm, b.adhesive_at_mm);
  EXPECT_EQ(dec.front().t_s, full.front().t_s);
  EXPECT_EQ(dec.back().t_s, full.back().t_s);
  for (std::size_t i = 1; i < dec.size(); ++i) EXPECT_LT(dec[i - 1].t_s, dec[i].t_s);
}

}  // namespace
}  // namespace rig::sim
