// How the replay's extraction may end before the contact point (real-speed
// calibration must be affordable), and what that does to the recorded peaks:
// - replay.end_when_free_mm: once no particle has touched the tool for that much travel the
//   tool force is exactly zero and stays so; the peaks must be bit-identical to a full run.
// - replay.extraction_window_mm: the run stops after that much travel; it is the same
//   simulation up to there, so its curve is the full run's prefix and its adhesion peak
//   is the full run's maximum over the window (equal when the full peak lies inside).
// Same bed, same seed: the runs are deterministic, so equalities are exact. The extraction
// is sped up (unvalidated) only to keep the test quick: what is tested is the ending.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "small_bed.hpp"

namespace rig::sim {
namespace {

TwinParams quick_params() {
  auto p = testing::small_params();
  p.replay.extraction_speedup = 20;
  p.replay.allow_unvalidated_speedup = true;
  p.particle_tool.surface_energy_j_m2 = 0.1;
  p.particle_tool.pull_off_force_n = -0.005;
  return p;
}

TEST(ExtractionEnd, EndingWhenNoParticleTouchesTheToolKeepsThePeaksExactly) {
  auto full_p = quick_params();
  full_p.replay.end_when_free_mm = 0;
  auto early_p = quick_params();
  early_p.replay.end_when_free_mm = 0.5;
  const auto m = testing::small_method(5.0);
  // On some beds a particle rides on the cone to the end of the stroke; take the first seed
  // whose tool comes free (most do).
  TwinRun full, early;
  std::uint64_t seed = 21;
  for (; seed < 29; ++seed) {
    const Bed bed = settle_bed(full_p, testing::small_specimen(), seed);
    early = run_on_bed(bed, early_p, m);
    if (!early.ended_when_free) continue;
    full = run_on_bed(bed, full_p, m);
    break;
  }
  ASSERT_TRUE(early.ended_when_free) << "the tool never came free on seeds 21-28";
  ASSERT_FALSE(full.ended_when_free);
  std::printf("seed %llu: free after %.3f mm of 5, %llu of %llu steps\n", static_cast<unsigned long long>(seed),
              early.extraction_end_mm, static_cast<unsigned long long>(early.steps),
              static_cast<unsigned long long>(full.steps));
  EXPECT_LT(early.extraction_end_mm, 5.0);
  EXPECT_LT(early.steps, full.steps);
  EXPECT_GT(full.peaks.adhesive_n, 0.0);
  // Bit-identical peaks and works: the early end drops only zero-force steps.
  EXPECT_EQ(early.peaks.adhesive_n, full.peaks.adhesive_n);
  EXPECT_EQ(early.peaks.adhesive_at_mm, full.peaks.adhesive_at_mm);
  EXPECT_EQ(early.peaks.compressive_n, full.peaks.compressive_n);
  EXPECT_DOUBLE_EQ(early.peaks.extraction_work_j, full.peaks.extraction_work_j);
  // The full run's force is zero from where the early one stopped.
  for (const auto& s : full.curve) {
    if (s.phase == common::Phase::extraction && 5.0 - s.displacement_mm > early.extraction_end_mm) {
      ASSERT_EQ(s.force_n, 0.0) << "force at " << s.displacement_mm << " mm after the tool came free";
    }
  }
}

TEST(ExtractionEnd, AWindowIsThePrefixOfTheFullRun) {
  auto full_p = quick_params();
  full_p.replay.end_when_free_mm = 0;
  const auto m = testing::small_method(5.0);
  const Bed bed = settle_bed(full_p, testing::small_specimen(), 22);
  const TwinRun full = run_on_bed(bed, full_p, m);
  ASSERT_GT(full.peaks.adhesive_n, 0.0);
  const double peak_travel_mm = 5.0 - full.peaks.adhesive_at_mm;

  // A window past the full run's peak: the same peak, bit for bit.
  auto wide_p = full_p;
  wide_p.replay.extraction_window_mm = std::min(5.0, peak_travel_mm + 0.5);
  const TwinRun wide = run_on_bed(bed, wide_p, m);
  EXPECT_EQ(wide.peaks.adhesive_n, full.peaks.adhesive_n);
  EXPECT_EQ(wide.peaks.compressive_n, full.peaks.compressive_n);
  EXPECT_DOUBLE_EQ(wide.extraction_window_mm, wide_p.replay.extraction_window_mm);
  EXPECT_NEAR(wide.curve.back().displacement_mm, 5.0 - wide.extraction_window_mm, 0.01);
  EXPECT_LT(wide.steps, full.steps);

  // A window that ends before the peak: the full run's maximum over that window (within the
  // decimation, which keeps every bucket's extremes: a bucket may straddle the window's end).
  auto narrow_p = full_p;
  narrow_p.replay.extraction_window_mm = 0.5 * peak_travel_mm;
  const TwinRun narrow = run_on_bed(bed, narrow_p, m);
  EXPECT_LE(narrow.peaks.adhesive_n, full.peaks.adhesive_n);
  const double bucket_mm = 5.0 / 1800.0 * 2;  // 45 % of 4000 points over the stroke, 2 per bucket
  EXPECT_GE(narrow.peaks.adhesive_n, common::adhesive_within_travel(full.curve, 5.0, narrow_p.replay.extraction_window_mm - bucket_mm));
  EXPECT_LE(narrow.peaks.adhesive_n, common::adhesive_within_travel(full.curve, 5.0, narrow_p.replay.extraction_window_mm + bucket_mm));
}

TEST(ExtractionEnd, NonsenseWindowsAreRefusedByName) {
  auto p = quick_params();
  p.replay.extraction_window_mm = -1;
  try {
    validate(p);
    FAIL() << "a negative window was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replay.extraction_window_mm"), std::string::npos) << e.what();
  }
  p = quick_params();
  p.replay.end_when_free_mm = 1000;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace rig::sim
