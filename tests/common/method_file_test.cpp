// Method files (TOML and JSON), `--set key=value`, NAME@V, and the instrument limits a
// custom method is checked against.
#include <gtest/gtest.h>

#include "rig/common/method.hpp"

using namespace rig::common;

namespace {

TestMethod custom() {
  auto m = *find_builtin_method("paper-500");
  m.name = "slow-100";
  m.version = 3;
  m.description = "tab\there, \"quoted\", back\\slash, §2.3";
  m.penetration_speed_mm_min = 100.0;
  m.penetration_depth_mm = 5.0;
  m.extraction_speed_mm_min = 20.0;
  m.hold_s = 0.1 + 0.2;  // 0.30000000000000004: must come back bit-identical
  m.zero_indicator = false;
  return m;
}

// The error text of f(), or "" when it does not throw std::invalid_argument.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MethodFile, TomlRoundTripsEveryFieldExactly) {
  const auto m = custom();
  const std::string text = to_toml(m);
  const auto back = method_from_toml(text);
  EXPECT_EQ(to_json(back), to_json(m)) << text;
  EXPECT_EQ(back.version, 3);
  EXPECT_EQ(back.hold_s, m.hold_s);
  // Every key is written, with its unit and default for the technician who edits it.
  for (const auto& k : method_keys()) EXPECT_NE(text.find(std::string("\n") + k.key + " = "), std::string::npos) << k.key;
  EXPECT_NE(text.find("penetration_speed_mm_min = 100.0  #"), std::string::npos) << text;
  EXPECT_NE(text.find("default 500 mm/min"), std::string::npos) << text;
}

TEST(MethodFile, TomlMayGiveOnlySomeKeysAndIntegersForSpeeds) {
  const auto m = method_from_toml("name = \"quick\"\npenetration_speed_mm_min = 100\nhold_s = 5\n");
  EXPECT_EQ(m.name, "quick");
  EXPECT_DOUBLE_EQ(m.penetration_speed_mm_min, 100.0);
  EXPECT_DOUBLE_EQ(m.hold_s, 5.0);
  EXPECT_DOUBLE_EQ(m.extraction_speed_mm_min, TestMethod{}.extraction_speed_mm_min);  // the default
}

TEST(MethodFile, UnknownKeyIsNamedWithTheKnownOnes) {
  for (const auto& e : {error_of([] { method_from_toml("name = \"x\"\nspeed = 100\n"); }),
                        error_of([] { method_from_json(R"({"name":"x","speed":100})"); })}) {
    EXPECT_NE(e.find("'speed'"), std::string::npos) << e;
    EXPECT_NE(e.find("penetration_speed_mm_min"), std::string::npos) << e;  // the known keys
  }
  EXPECT_NE(error_of([] { method_from_toml("name = \"x\"\n[stand]\nspeed = 1\n"); }).find("'stand'"),
            std::string::npos);
}

TEST(MethodFile, BadValuesNameTheKeyTheValueAndTheRange) {
  const auto range = error_of([] { method_from_toml("name = \"x\"\npenetration_depth_mm = 70.0\n"); });
  EXPECT_NE(range.find("penetration_depth_mm"), std::string::npos) << range;
  EXPECT_NE(range.find("70"), std::string::npos) << range;
  EXPECT_NE(range.find("[0.1, 61]"), std::string::npos) << range;
  const auto type = error_of([] { method_from_toml("name = \"x\"\nhold_s = \"long\"\n"); });
  EXPECT_NE(type.find("'hold_s' must be a number"), std::string::npos) << type;
  // A boolean is not a speed (nlohmann would read true as 1 mm/min).
  EXPECT_NE(error_of([] { method_from_json(R"({"name":"x","hold_s":true})"); }).find("hold_s"), std::string::npos);
  EXPECT_NE(error_of([] { method_from_toml("name = \"x\"\nzero_indicator = 1\n"); }).find("true or false"),
            std::string::npos);
  const auto syntax = error_of([] { method_from_toml("name = \"x\"\nhold_s = = 3\n"); });
  EXPECT_NE(syntax.find("line 2"), std::string::npos) << syntax;
}

TEST(MethodFile, SpeedsOutsideTheStandsRangeAreRefused) {
  // ESM303: 0.5..1100 mm/min (kStandMinSpeed_mm_min, kStandMaxSpeed_mm_min).
  for (const char* key : {"approach_speed_mm_min", "penetration_speed_mm_min", "extraction_speed_mm_min",
                          "return_speed_mm_min"}) {
    const auto fast = error_of([&] { with_settings(custom(), {{key, "1100.5"}}); });
    EXPECT_NE(fast.find(key), std::string::npos) << fast;
    EXPECT_NE(fast.find("[0.5, 1100] mm/min"), std::string::npos) << fast;
    EXPECT_NE(error_of([&] { with_settings(custom(), {{key, "0.4"}}); }), "");
    EXPECT_EQ(error_of([&] { with_settings(custom(), {{key, "1100"}}); }), "");
  }
}

TEST(MethodFile, AMethodTheIndicatorCannotResolveIsRefusedNamingMenu2202) {
  // 1000 mm/min x 20 samples/mm = 333 frames/s > the CI-600A's 200 (menu 2102 at 200/s).
  const auto e = error_of([] {
    with_settings(custom(), {{"penetration_speed_mm_min", "1000"}, {"min_samples_per_mm", "20"}});
  });
  EXPECT_NE(e.find("2202"), std::string::npos) << e;
  EXPECT_NE(e.find("333.3 frames/s"), std::string::npos) << e;
  // 600 mm/min x 20 = exactly 200 frames/s: allowed.
  EXPECT_EQ(error_of([] { with_settings(custom(), {{"penetration_speed_mm_min", "600"}, {"min_samples_per_mm", "20"}}); }),
            "");
}

TEST(MethodFile, SettingsApplyTogetherThenValidate) {
  // force_limit 40 N alone is fine; contact threshold 50 N alone is above the limit of the
  // first... order must not matter: only the final combination is checked.
  const auto m = with_settings(custom(), {{"contact_threshold_n", "50"}, {"force_limit_n", "60"}, {"zero_indicator", "true"}});
  EXPECT_DOUBLE_EQ(m.contact_threshold_n, 50.0);
  EXPECT_TRUE(m.zero_indicator);
  EXPECT_NE(error_of([] { with_settings(custom(), {{"contact_threshold_n", "50"}, {"force_limit_n", "40"}}); }), "");
  EXPECT_NE(error_of([] { with_settings(custom(), {{"hold_s", "5s"}}); }).find("'5s'"), std::string::npos);
  EXPECT_NE(error_of([] { with_settings(custom(), {{"speed", "5"}}); }).find("hold_s"), std::string::npos);
  EXPECT_NE(error_of([] { with_settings(custom(), {{"version", "5"}}); }), "");
}

TEST(MethodFile, RefsAreNameOrNameAtVersion) {
  EXPECT_EQ(parse_method_ref("slow-100").name, "slow-100");
  EXPECT_FALSE(parse_method_ref("slow-100").version);
  EXPECT_EQ(parse_method_ref("slow-100@2").version, 2);
  EXPECT_EQ(parse_method_ref("slow-100@2").name, "slow-100");
  for (const char* bad : {"slow@", "slow@0", "slow@x", "@2", "slow@2x"})
    EXPECT_THROW(parse_method_ref(bad), std::invalid_argument) << bad;
}

TEST(MethodFile, SameContentIgnoresOnlyTheVersion) {
  auto a = custom(), b = custom();
  b.version = 7;
  EXPECT_TRUE(same_content(a, b));
  b.description += ".";
  EXPECT_FALSE(same_content(a, b));
}
