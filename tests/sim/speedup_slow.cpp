// The quasi-static extraction speed-up (replay.extraction_speedup) must leave the adhesion
// peak within 3 % of the real-speed (5 mm/min) one. Same bed, same seed. Measured on this
// bed: −0.25 % at ×2, +0.34 % at ×4, −2.55 % at ×10. 3 % is a tenth of the seed-to-seed
// spread of the adhesion peak on the paper's beds (CV 30–60 %), and a calibration fits and
// replays at the same factor, so such a bias goes into the fitted values. With the
// elastic–plastic rolling spring (the default on all three families) validate() accepts
// factors up to kQuasiStaticSpeedupMax = 10 on this evidence; with the constant-torque
// rolling it is not quasi-static (−12.4 % at ×2, +4.2 % at ×4 on this bed), so that model
// keeps the speed-up refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "small_bed.hpp"

namespace rig::sim {
namespace {

TEST(QuasiStatic, SpeedUpKeepsTheAdhesionPeakWithin3Percent) {
  auto p = testing::small_params();
  ASSERT_EQ(p.particle_tool.rolling_model, RollingModel::elastic_plastic);
  p.particle_tool.pull_off_force_n = -0.05;
  p.particle_tool.surface_energy_j_m2 = 0.5;
  const auto m = testing::small_method(3.0);
  const Bed bed = settle_bed(p, testing::small_specimen(), 5);
  const TwinRun real = run_on_bed(bed, p, m);
  ASSERT_GT(real.peaks.adhesive_n, 0.0);
  for (double s : {2.0, 4.0, kQuasiStaticSpeedupMax}) {
    auto q = p;
    q.replay.extraction_speedup = s;  // accepted without allow_unvalidated_speedup
    const TwinRun fast = run_on_bed(bed, q, m);
    EXPECT_NEAR(fast.peaks.adhesive_n, real.peaks.adhesive_n, 0.03 * real.peaks.adhesive_n) << "speed-up " << s;
    EXPECT_DOUBLE_EQ(fast.peaks.compressive_n, real.peaks.compressive_n) << "the push-in is not sped up";
    std::printf("speed-up %g: adhesion %.5f N vs real %.5f N (%.2f %%), wall %.1f s vs %.1f s\n", s,
                fast.peaks.adhesive_n, real.peaks.adhesive_n,
                100 * (fast.peaks.adhesive_n - real.peaks.adhesive_n) / real.peaks.adhesive_n, fast.wall_s, real.wall_s);
  }
}

}  // namespace
}  // namespace rig::sim
