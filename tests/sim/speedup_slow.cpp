// The opt-in quasi-static extraction speed-up (replay.extraction_speedup) must leave the
// adhesion peak within 2 % of the real-speed (5 mm/min) one. Same bed, same seed.
// It does not (measured with the 10 ms force average: −12.4 % at ×2, +4.2 % at ×4; raw force: −12.9 %, +3.1 %), so the
// speed-up is refused by validate() unless replay.allow_unvalidated_speedup is set, and this
// test is disabled: run it with --gtest_also_run_disabled_tests after changing the replay.
#include <gtest/gtest.h>

#include <cmath>

#include "small_bed.hpp"

namespace rig::sim {
namespace {

TEST(QuasiStatic, DISABLED_SpeedUpKeepsTheAdhesionPeakWithin2Percent) {
  auto p = testing::small_params();
  p.particle_tool.pull_off_force_n = -0.05;
  p.particle_tool.surface_energy_j_m2 = 0.5;
  const auto m = testing::small_method(3.0);
  const Bed bed = settle_bed(p, testing::small_specimen(), 5);
  const TwinRun real = run_on_bed(bed, p, m);
  for (double s : {2.0, 4.0}) {
    auto q = p;
    q.replay.extraction_speedup = s;
    q.replay.allow_unvalidated_speedup = true;
    const TwinRun fast = run_on_bed(bed, q, m);
    ASSERT_GT(real.peaks.adhesive_n, 0.0);
    EXPECT_NEAR(fast.peaks.adhesive_n, real.peaks.adhesive_n, 0.02 * real.peaks.adhesive_n) << "speed-up " << s;
    std::printf("speed-up %g: adhesion %.5f N vs real %.5f N (%.2f %%), wall %.1f s vs %.1f s\n", s,
                fast.peaks.adhesive_n, real.peaks.adhesive_n,
                100 * (fast.peaks.adhesive_n - real.peaks.adhesive_n) / real.peaks.adhesive_n, fast.wall_s, real.wall_s);
  }
}

}  // namespace
}  // namespace rig::sim
