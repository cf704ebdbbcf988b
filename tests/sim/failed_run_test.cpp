// A replay that fails on one bed must not take the other beds' runs with it (one
// unstable bed ended a ten-seed calibration after 10 of 12 conditions). try_run_on_beds
// returns the completed runs, identical to running those beds alone, and the failed one
// with its seed and what happened; a parameter error still throws for every bed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rig/sim/state.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {

TwinParams quick_params() {
  auto p = testing::small_params();
  p.replay.extraction_speedup = 20;  // unvalidated: this tests the bookkeeping, not the physics
  p.replay.allow_unvalidated_speedup = true;
  return p;
}

// The bed with its last particle's position made non-finite: the replay runs to the end
// (a NaN particle has no contacts) and its final check refuses the run.
Bed corrupted(const Bed& good) {
  Bed b = good;
  auto s = std::make_shared<Snapshot>(*good.state);
  const std::size_t last = s->p.size() - 1;
  s->p.x[last] = s->p.y[last] = s->p.z[last] = std::numeric_limits<double>::quiet_NaN();
  b.state = s;
  b.seed = 99;
  return b;
}

TEST(FailedRun, OneBadBedLeavesTheOtherRunsIntactAndSaysWhich) {
  const auto p = quick_params();
  const auto m = testing::small_method(3.0);
  const Bed a = settle_bed(p, testing::small_specimen(), 31);
  const Bed c = settle_bed(p, testing::small_specimen(), 32);
  const std::vector<Bed> beds{a, corrupted(a), c};

  const BedRuns batch = try_run_on_beds(beds, p, m, 2);
  ASSERT_EQ(batch.runs.size(), 2u);
  ASSERT_EQ(batch.failed.size(), 1u);
  EXPECT_EQ(batch.failed[0].seed, 99u);
  EXPECT_NE(batch.failed[0].error.find("seed 99"), std::string::npos) << batch.failed[0].error;
  EXPECT_NE(batch.failed[0].error.find("left the container"), std::string::npos) << batch.failed[0].error;
  EXPECT_NE(batch.failed[0].error.find("non-finite"), std::string::npos) << batch.failed[0].error;

  // The survivors, in bed order, are exactly the runs of those beds on their own.
  const TwinRun alone_a = run_on_bed(a, p, m), alone_c = run_on_bed(c, p, m);
  EXPECT_EQ(batch.runs[0].seed, 31u);
  EXPECT_EQ(batch.runs[1].seed, 32u);
  EXPECT_EQ(batch.runs[0].peaks.adhesive_n, alone_a.peaks.adhesive_n);
  EXPECT_EQ(batch.runs[0].peaks.compressive_n, alone_a.peaks.compressive_n);
  EXPECT_EQ(batch.runs[1].peaks.compressive_n, alone_c.peaks.compressive_n);

  // run_on_beds (all or nothing) still throws for the same batch.
  EXPECT_THROW(run_on_beds(beds, p, m, 2), std::runtime_error);
}

TEST(FailedRun, ParametersTheTwinRefusesStillThrow) {
  auto p = quick_params();
  const Bed a = settle_bed(p, testing::small_specimen(), 31);
  p.replay.allow_unvalidated_speedup = false;  // x20 without the opt-in: refused for every bed
  const std::vector<Bed> beds{a};
  EXPECT_THROW(try_run_on_beds(beds, p, testing::small_method(3.0), 1), std::invalid_argument);
}

}  // namespace
}  // namespace rig::sim
