// The default paper bed (sandy loam 10 %, 88 × 40 mm container, 10 mm spheres): bulk density
// within ±2 % of Table 8, 30 mm penetration at 500 mm/min without losing a particle.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/common/reference.hpp"
#include "rig/sim/state.hpp"
#include "rig/sim/twin.hpp"

namespace rig::sim {
namespace {

TEST(PaperBed, SettlesToTheSpecimenAndTakesTheFullPenetration) {
  auto p = TwinParams::named("sandy-loam");
  p.replay.extraction_speedup = 100;  // extraction only to finish the run quickly
  p.replay.allow_unvalidated_speedup = true;
  const auto spec = common::reference_specimen("sandy loam", 10);
  const Bed bed = settle_bed(p, spec, 1);
  EXPECT_LE(std::abs(bed.bulk_density_error_pct), 2.0);
  EXPECT_NEAR(bed.height_mm, spec.height_mm, 5.0);  // within half a particle diameter
  EXPECT_GT(bed.particle_count, 200u);               // paper §2.6: about 250–300
  EXPECT_LT(bed.particle_count, 320u);
  const TwinRun r = run_on_bed(bed, p, *common::find_builtin_method("paper-500"));  // throws if one leaves
  EXPECT_GT(r.peaks.compressive_n, 0.5);
  EXPECT_GT(r.peaks.compressive_at_mm, 15.0);
  EXPECT_NEAR(r.curve.back().displacement_mm, 0.0, 0.01);
}

}  // namespace
}  // namespace rig::sim
