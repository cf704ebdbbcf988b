// The one place a twin run becomes a stored db::SimulationRun (calibrate, validate, replay).
#include <gtest/gtest.h>

#include "rig/calibration/stored_run.hpp"

namespace rig::calibration {
namespace {

TEST(StoredRun, CarriesTheConditionParametersSeedPeaksAndDecimatedCurve) {
  sim::TwinRun run;
  run.seed = 7;
  run.wall_s = 12.5;
  run.peaks.compressive_n = 31.0;
  run.peaks.adhesive_n = 1.25;
  for (int i = 0; i < 5000; ++i) run.curve.push_back({i * 0.01, i * 0.001, 0.5, common::Phase::penetration});
  const auto sr = simulation_run_record({"replay", "loam", 20.0, 3, "{\"k\":1}", 9, 4, 1000}, run);
  EXPECT_EQ(sr.purpose, "replay");
  EXPECT_EQ(sr.texture, "loam");
  EXPECT_DOUBLE_EQ(sr.water_content_pct, 20.0);
  EXPECT_EQ(sr.method_id, 3);
  EXPECT_EQ(sr.parameters_json, "{\"k\":1}");
  EXPECT_EQ(sr.calibration_id, std::optional<db::Id>(9));
  EXPECT_EQ(sr.trial_id, std::optional<db::Id>(4));
  EXPECT_EQ(sr.seed, 7u);
  EXPECT_DOUBLE_EQ(sr.wall_s, 12.5);
  EXPECT_DOUBLE_EQ(sr.compressive_n, 31.0);
  EXPECT_DOUBLE_EQ(sr.adhesive_n, 1.25);
  EXPECT_LE(sr.curve.size(), 1000u);
  EXPECT_GT(sr.curve.size(), 2u);
  EXPECT_TRUE(sr.build_id.empty());  // the store fills common::build_id()
  const auto cal = simulation_run_record({"calibrate", "loam", 20.0, 3, "{}", std::nullopt, std::nullopt, 800}, run);
  EXPECT_FALSE(cal.calibration_id);
  EXPECT_FALSE(cal.trial_id);
}

}  // namespace
}  // namespace rig::calibration
