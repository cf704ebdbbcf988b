#include <gtest/gtest.h>

#include "rig/common/cone.hpp"
#include "rig/common/method.hpp"
#include "rig/common/motion.hpp"

using namespace rig::common;

TEST(Method, BuiltinsAreThePapersThreeSpeeds) {
  ASSERT_EQ(builtin_methods().size(), 3u);
  for (double v : {50.0, 250.0, 500.0}) {
    auto m = find_builtin_method("paper-" + std::to_string(int(v)));
    ASSERT_TRUE(m);
    EXPECT_DOUBLE_EQ(m->penetration_speed_mm_min, v);
    EXPECT_DOUBLE_EQ(m->extraction_speed_mm_min, 5.0);
    EXPECT_DOUBLE_EQ(m->penetration_depth_mm, 30.0);
    EXPECT_NO_THROW(validate(*m));
  }
  EXPECT_FALSE(find_builtin_method("paper-42"));
}

TEST(Method, RequiredRateIsOneSamplePerFifthMillimetre) {
  auto m = *find_builtin_method("paper-500");
  // 500 mm/min = 8.33 mm/s; 5 samples/mm -> 41.7 samples/s (so the 2 frames/s factory
  // default of menu 2202 is far too coarse).
  EXPECT_NEAR(m.required_sample_rate_hz(), 500.0 / 60.0 * 5.0, 1e-12);
  EXPECT_NEAR(m.penetration_duration_s(), 3.6, 1e-12);
  EXPECT_NEAR(m.extraction_duration_s(), 360.0, 1e-9);
}

TEST(Method, ValidationNamesTheField) {
  auto m = *find_builtin_method("paper-500");
  m.penetration_speed_mm_min = -3;
  try {
    validate(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("penetration_speed_mm_min"), std::string::npos);
  }
  m = *find_builtin_method("paper-500");
  m.name = "bad name";
  EXPECT_THROW(validate(m), std::invalid_argument);
}

TEST(Method, JsonRoundTripAndUnknownKeys) {
  auto m = *find_builtin_method("paper-250");
  m.hold_s = 2.5;
  auto back = method_from_json(to_json(m));
  EXPECT_EQ(back.name, m.name);
  EXPECT_DOUBLE_EQ(back.hold_s, 2.5);
  EXPECT_DOUBLE_EQ(back.penetration_speed_mm_min, 250.0);
  EXPECT_THROW(method_from_json(R"({"name":"x","depth":3})"), std::invalid_argument);
  EXPECT_THROW(method_from_json(R"({"name":"x","hold_s":"long"})"), std::invalid_argument);
  EXPECT_THROW(method_from_json("{nope"), std::invalid_argument);
}

TEST(Motion, ProfileFollowsTheProtocol) {
  auto m = *find_builtin_method("paper-500");
  m.hold_s = 1.0;
  MotionProfile p(m);
  EXPECT_NEAR(p.penetration_end_s(), 3.6, 1e-12);
  EXPECT_NEAR(p.hold_end_s(), 4.6, 1e-12);
  EXPECT_NEAR(p.extraction_end_s(), 364.6, 1e-9);
  auto a = p.at(1.8);
  EXPECT_EQ(a.phase, Phase::penetration);
  EXPECT_NEAR(a.depth_mm, 15.0, 1e-12);
  EXPECT_NEAR(a.velocity_mm_s, 500.0 / 60.0, 1e-12);
  EXPECT_EQ(p.at(4.0).phase, Phase::hold);
  auto e = p.at(4.6 + 180.0);
  EXPECT_EQ(e.phase, Phase::extraction);
  EXPECT_NEAR(e.depth_mm, 15.0, 1e-9);
  EXPECT_NEAR(e.velocity_mm_s, -5.0 / 60.0, 1e-12);
  EXPECT_EQ(p.at(1e6).phase, Phase::done);
}

TEST(Cone, Table3Geometry) {
  ConeGeometry c;
  EXPECT_NEAR(c.cone_height_mm(), 31.1, 0.05);  // 16 mm / tan(54.4 deg / 2) from Table 3
  EXPECT_NEAR(c.generatrix_mm(), 35.0, 0.1);    // Table 3: 35 mm generatrix
  EXPECT_NEAR(c.lateral_area_m2(), 1.759e-3, 0.005e-3);
}

TEST(Phase, NamesRoundTrip) {
  for (auto p : {Phase::idle, Phase::zeroing, Phase::approach, Phase::penetration, Phase::hold,
                 Phase::extraction, Phase::return_home, Phase::done})
    EXPECT_EQ(phase_from_string(to_string(p)), p);
  EXPECT_FALSE(phase_from_string("bogus"));
}

TEST(Method, JsonNumbersOutOfRangeAreRefusedNotUndefined) {
  // Found by fuzz_method_json: a float version (1e99) was cast to int (UB), and a number
  // beyond a double escaped as out_of_range.
  EXPECT_THROW(method_from_json(R"({"name":"x","version":1e99})"), std::invalid_argument);
  EXPECT_THROW(method_from_json(R"({"name":"x","version":1.5})"), std::invalid_argument);
  EXPECT_THROW(method_from_json(R"({"name":"x","hold_s":8.8e80000000000})"), std::invalid_argument);
  EXPECT_EQ(method_from_json(R"({"name":"x","version":3})").version, 3);
}

// The fast part of the approach: off by default (today's approach), refused when it would
// leave no slow part to find the contact, its speed held to the ESM303's range, and
// carried by every file format.
TEST(Method, FastApproachIsOffByDefaultAndMustLeaveASlowPart) {
  const TestMethod d;
  EXPECT_DOUBLE_EQ(d.fast_approach_mm, 0.0);
  EXPECT_DOUBLE_EQ(d.fast_approach_speed_mm_min, 100.0);
  auto expect_refused = [](const TestMethod& m, const std::string& field, const std::string& text) {
    try {
      validate(m);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + field + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(text), std::string::npos) << what;
    }
  };
  auto m = *find_builtin_method("paper-500");
  m.fast_approach_mm = 60.0;  // = max_approach_mm: nothing left at the approach speed
  expect_refused(m, "fast_approach_mm", "60 mm must be below max_approach_mm (60 mm)");
  m.fast_approach_mm = -1.0;
  expect_refused(m, "fast_approach_mm", "outside [0, 500] mm");
  m.fast_approach_mm = 25.0;
  m.fast_approach_speed_mm_min = 1200.0;
  expect_refused(m, "fast_approach_speed_mm_min", "the ESM303's speed range");
  m.fast_approach_speed_mm_min = 0.4;
  expect_refused(m, "fast_approach_speed_mm_min", "the ESM303's speed range");
  m.fast_approach_speed_mm_min = 300.0;
  EXPECT_NO_THROW(validate(m));
  const auto back = method_from_json(to_json(m));
  EXPECT_DOUBLE_EQ(back.fast_approach_mm, 25.0);
  EXPECT_DOUBLE_EQ(back.fast_approach_speed_mm_min, 300.0);
  const auto from_toml = method_from_toml(to_toml(m));
  EXPECT_DOUBLE_EQ(from_toml.fast_approach_mm, 25.0);
  EXPECT_DOUBLE_EQ(from_toml.fast_approach_speed_mm_min, 300.0);
  const auto set = with_settings(*find_builtin_method("paper-500"), {{"fast_approach_mm", "40"}});
  EXPECT_DOUBLE_EQ(set.fast_approach_mm, 40.0);
  // A method stored before these keys existed reads back with the approach as it ran.
  const auto old = method_from_json(R"({"name":"old","max_approach_mm":30.0})");
  EXPECT_DOUBLE_EQ(old.fast_approach_mm, 0.0);
}
