// How a replay or validation inherits the twin settings of its calibration
// (twin_options_with_calibration): the extraction window, speed-up, contacts and overlay
// recorded with the calibration are used unless the command line gives its own.
#include <gtest/gtest.h>

#include "rig/calibration/twin_setup.hpp"

namespace rig::calibration {
namespace {

Calibration calibration_with(const TwinOptions& made_with) {
  Calibration c;
  c.name = "c";
  c.applies_to = made_with.apply_to;
  c.extraction_speedup = made_with.extraction_speedup;
  c.params_overlay_json = overlay_json(made_with);
  return c;
}

TEST(TwinSetup, ReplayTakesTheCalibrationsWindowContactsAndOverlay) {
  TwinOptions made;
  made.apply_to = "tool";
  made.extraction_window_mm = 5;
  made.set = {"numerics.rayleigh_fraction=0.15"};
  const auto o = twin_options_with_calibration(calibration_with(made), TwinOptions{}, true);
  EXPECT_DOUBLE_EQ(o.extraction_window_mm, 5.0);
  EXPECT_EQ(o.apply_to, "tool");
  ASSERT_EQ(o.set.size(), 1u);
  EXPECT_EQ(o.set[0], "numerics.rayleigh_fraction=0.15");
  const auto p = twin_params_for("loam", o);
  EXPECT_DOUBLE_EQ(p.replay.extraction_window_mm, 5.0);
  EXPECT_DOUBLE_EQ(p.numerics.rayleigh_fraction, 0.15);
}

TEST(TwinSetup, TheCommandLineWindowWins) {
  TwinOptions made;
  made.extraction_window_mm = 5;
  TwinOptions given;
  given.extraction_window_mm = 0;  // --extraction-window-mm 0: the whole stroke
  const auto o = twin_options_with_calibration(calibration_with(made), given, true);
  EXPECT_DOUBLE_EQ(o.extraction_window_mm, 0.0);
  EXPECT_DOUBLE_EQ(twin_params_for("loam", o).replay.extraction_window_mm, 0.0);
}

TEST(TwinSetup, OlderCalibrationsReplayTheWholeStroke) {
  Calibration c;
  c.applies_to = "soil";
  c.params_overlay_json = R"({"file":"","set":[],"apply_to":"soil","allow_unvalidated_speedup":true})";
  c.extraction_speedup = 100;
  const auto o = twin_options_with_calibration(c, TwinOptions{}, true);
  EXPECT_DOUBLE_EQ(o.extraction_window_mm, 0.0);
  EXPECT_DOUBLE_EQ(o.extraction_speedup, 100.0);
  EXPECT_TRUE(o.allow_unvalidated_speedup);
}

TEST(TwinSetup, DescribesTheExtraction) {
  TwinOptions o;
  o.extraction_window_mm = 5;
  EXPECT_EQ(describe_extraction(o), "extraction at real speed over the first 5 mm");
  o.extraction_window_mm = -1;
  EXPECT_EQ(describe_extraction(o), "extraction at real speed over the whole stroke");
}

}  // namespace
}  // namespace rig::calibration
