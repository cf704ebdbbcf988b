// Control-line parsing and the TOML configuration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <utility>
#include <variant>

#include "rig/emulate/config.hpp"
#include "rig/emulate/control_protocol.hpp"

namespace re = rig::emulate;

TEST(ControlProtocol, Parses) {
  auto r = re::parse_control_line("garbage 0.25\n");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).verb, re::ControlVerb::garbage);
  EXPECT_DOUBLE_EQ(std::get<re::ControlRequest>(r).number, 0.25);
  r = re::parse_control_line("unplug stand");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).port, re::Port::stand);
  r = re::parse_control_line("stand-mute on");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_TRUE(std::get<re::ControlRequest>(r).on);
  r = re::parse_control_line("set adhesive-n 2.2");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).key, "adhesive-n");
  for (const char* bad : {"garbage 2", "burst 0", "overload maybe", "unplug printer", "set colour 3", "fly", ""})
    EXPECT_TRUE(std::holds_alternative<std::string>(re::parse_control_line(bad))) << bad;
}

// The stand-motion commands the reliability tests drive: `move up|down|stop` (motion rigd
// did not command) and `ignore-stops N` (stops lost on the line).
TEST(ControlProtocol, ParsesMoveAndIgnoreStopsAndRefusesTheirBadForms) {
  for (const auto& [line, dir] : {std::pair{"move up", 'u'}, std::pair{"move down\r\n", 'd'}, std::pair{"move stop", 's'}}) {
    auto r = re::parse_control_line(line);
    ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r)) << line;
    EXPECT_EQ(std::get<re::ControlRequest>(r).verb, re::ControlVerb::move) << line;
    EXPECT_EQ(std::get<re::ControlRequest>(r).direction, dir) << line;
  }
  auto r = re::parse_control_line("ignore-stops 3");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).verb, re::ControlVerb::ignore_stops);
  EXPECT_DOUBLE_EQ(std::get<re::ControlRequest>(r).number, 3.0);
  for (const char* bad : {"move", "move sideways", "move up 2", "ignore-stops", "ignore-stops -1", "ignore-stops 1.5",
                          "ignore-stops 1001", "ignore-stops many"}) {
    auto b = re::parse_control_line(bad);
    ASSERT_TRUE(std::holds_alternative<std::string>(b)) << bad;
    const std::string& why = std::get<std::string>(b);
    EXPECT_NE(why.find(std::string(bad).substr(0, 4) == "move" ? "move needs" : "ignore-stops needs"), std::string::npos)
        << bad << ": " << why;
  }
}

TEST(ControlProtocol, ParsesSpecimenWithQuotedOrBareMultiWordTexture) {
  for (const char* line : {"specimen \"sandy loam\" 15", "specimen sandy loam 15\r\n", "specimen  \" Sandy LOAM \"  15",
                           "specimen SANDY   loam 15.0"}) {
    auto r = re::parse_control_line(line);
    ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r)) << line << ": " << std::get<std::string>(r);
    const auto& q = std::get<re::ControlRequest>(r);
    EXPECT_EQ(q.verb, re::ControlVerb::specimen) << line;
    EXPECT_EQ(q.key, "sandy loam") << line;
    EXPECT_DOUBLE_EQ(q.number, 15.0) << line;
  }
  auto r = re::parse_control_line("specimen loam 17.5");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).key, "loam");
  EXPECT_DOUBLE_EQ(std::get<re::ControlRequest>(r).number, 17.5);
  EXPECT_NE(re::control_help().find("specimen TEXTURE WATER"), std::string_view::npos);
}

TEST(ControlProtocol, SpecimenErrorsNameTheCommandAndTheAllowedValues) {
  struct Case {
    const char* line;
    const char* expect;  // in the error
  };
  for (const Case& c : {Case{"specimen", "specimen needs TEXTURE WATER"}, Case{"specimen loam", "specimen needs TEXTURE WATER"},
                        Case{"specimen \"sandy loam 15", "unterminated quote"},
                        Case{"specimen \"sandy loam\"", "specimen needs TEXTURE WATER"},
                        Case{"specimen loam wet", "water content 'wet' is not a number"},
                        Case{"specimen \"loam\" 15 20", "water content '15 20' is not a number"},
                        Case{"specimen clay 15", "sandy loam, sandy clay loam, loam"},
                        Case{"specimen \"sandy loam\" 30", "outside 10-25 %"},
                        Case{"specimen loam 5", "outside 10-25 %"}}) {
    auto r = re::parse_control_line(c.line);
    ASSERT_TRUE(std::holds_alternative<std::string>(r)) << c.line;
    const std::string& why = std::get<std::string>(r);
    EXPECT_EQ(why.rfind("specimen", 0), 0u) << c.line << ": " << why;
    EXPECT_NE(why.find(c.expect), std::string::npos) << c.line << ": " << why;
  }
  auto r = re::parse_control_line("set rate-exponent 0");
  ASSERT_TRUE(std::holds_alternative<re::ControlRequest>(r));
  EXPECT_EQ(std::get<re::ControlRequest>(r).key, "rate-exponent");
}

namespace {
std::string write_temp(const std::string& text) {
  char name[] = "/tmp/rig-emu-cfg-XXXXXX";
  const int fd = ::mkstemp(name);
  ::close(fd);
  std::ofstream(name) << text;
  return name;
}
}  // namespace

TEST(Config, TomlSectionsApply) {
  const std::string path = write_temp(
      "indicator-link = \"/tmp/x\"\nseed = 7\n[indicator]\nformat = \"and18\"\nmode = \"command\"\n"
      "device-id = 44\nbaud = 115200\nframing = \"7E1\"\n[stand]\nspeed = 250\n[soil]\nadhesive-n = 2.2\n"
      "[faults]\ngarbage = 0.1\nsilence = true\n");
  re::EmulatorConfig c;
  re::apply_toml_file(path, c);
  ::unlink(path.c_str());
  EXPECT_EQ(c.indicator_link, "/tmp/x");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.indicator.format, re::FrameFormat::and18);
  EXPECT_EQ(c.mode, re::OutputMode::command);
  EXPECT_EQ(c.indicator.device_id, 44);
  EXPECT_EQ(c.baud, 115200);
  EXPECT_EQ(c.framing.bits_per_char(), 10);
  EXPECT_DOUBLE_EQ(c.stand.programmed_speed_mm_min, 250.0);
  EXPECT_DOUBLE_EQ(c.soil.adhesive_n, 2.2);
  EXPECT_DOUBLE_EQ(c.faults.garbage_rate, 0.1);
  EXPECT_TRUE(c.faults.silence);
  EXPECT_NO_THROW(c.validate());
}

TEST(Config, ErrorsNameFileLineAndKey) {
  const std::string path = write_temp("[indicator]\nformat = \"cas22\"\nbaudrate = 9600\n");
  re::EmulatorConfig c;
  try {
    re::apply_toml_file(path, c);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":3:"), std::string::npos) << what;
    EXPECT_NE(what.find("indicator.baudrate"), std::string::npos) << what;
  }
  std::ofstream(path) << "[indicator]\nformat = \"cas99\"\n";
  EXPECT_THROW(re::apply_toml_file(path, c), std::runtime_error);
  ::unlink(path.c_str());
}

namespace {
// The config of a TOML file, resolved as rig-emulate does after all sources.
re::EmulatorConfig resolved(const std::string& toml) {
  const std::string path = write_temp(toml);
  re::EmulatorConfig c;
  try {
    re::apply_toml_file(path, c);
    c.resolve_specimen();
  } catch (...) {
    ::unlink(path.c_str());
    throw;
  }
  ::unlink(path.c_str());
  return c;
}
std::string error_of(const std::string& toml) {
  try {
    resolved(toml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}
}  // namespace

TEST(Config, SoilSpecimenKeysSetTheLawFromTable10) {
  const auto c = resolved("[soil]\ntexture = \" Loam\"\nwater-pct = 15\n");
  ASSERT_TRUE(c.specimen);
  EXPECT_EQ(c.specimen->texture, "loam");
  EXPECT_DOUBLE_EQ(c.specimen->water_pct, 15.0);
  EXPECT_DOUBLE_EQ(c.soil.compressive_n_at_ref, 74.337);
  EXPECT_DOUBLE_EQ(c.soil.adhesive_n, 0.883);
  // The rate terms through Table 11's loam 15 %: 49.133 N and 1.147 N at 50 mm/min.
  EXPECT_DOUBLE_EQ(c.specimen->compressive_50_n, 49.133);
  EXPECT_DOUBLE_EQ(c.specimen->adhesive_50_n, 1.147);
  EXPECT_NEAR(c.soil.rate_exponent, std::log10(74.337 / 49.133), 1e-12);
  EXPECT_NEAR(c.soil.adhesion_rate_per_decade, (0.883 - 1.147) / 0.883, 1e-12);
  EXPECT_NO_THROW(c.validate());

  // Without a specimen the law is the built-in one, with no rate term.
  const auto plain = resolved("[soil]\nsurface-mm = -3\n");
  EXPECT_FALSE(plain.specimen);
  EXPECT_DOUBLE_EQ(plain.soil.compressive_n_at_ref, 60.0);
  EXPECT_DOUBLE_EQ(plain.soil.adhesive_n, 1.5);
  EXPECT_EQ(plain.soil.rate_exponent, 0.0);
  EXPECT_EQ(plain.soil.adhesion_rate_per_decade, 0.0);
}

TEST(Config, ExplicitSoilKeysWinOverTheSpecimen) {
  const auto c = resolved("[soil]\ntexture = \"sandy loam\"\nwater-pct = 20\ncompressive-n = 50\nrate-exponent = 0\n");
  ASSERT_TRUE(c.specimen);
  EXPECT_DOUBLE_EQ(c.soil.compressive_n_at_ref, 50.0);
  EXPECT_DOUBLE_EQ(c.soil.adhesive_n, 1.765);  // not given: the specimen's
  EXPECT_EQ(c.soil.rate_exponent, 0.0);
  const auto a = resolved("[soil]\ntexture = \"sandy loam\"\nwater-pct = 20\nadhesive-n = 3\n");
  EXPECT_DOUBLE_EQ(a.soil.compressive_n_at_ref, 74.141);
  EXPECT_DOUBLE_EQ(a.soil.adhesive_n, 3.0);
  EXPECT_NEAR(a.soil.rate_exponent, std::log10(74.141 / 45.112), 1e-12);  // Tables 10 / 11
  // An explicit adhesion-rate-per-decade wins over the specimen's too; rate-exponent alone
  // leaves the specimen's adhesion rate.
  const auto d = resolved("[soil]\ntexture = \"sandy loam\"\nwater-pct = 20\nadhesion-rate-per-decade = 0\n");
  EXPECT_EQ(d.soil.adhesion_rate_per_decade, 0.0);
  EXPECT_NEAR(d.soil.rate_exponent, std::log10(74.141 / 45.112), 1e-12);
  EXPECT_NEAR(c.soil.adhesion_rate_per_decade, (1.765 - 1.785) / 1.765, 1e-12);
  // A flag given after the file (main.cpp sets the value and the *_given mark) wins too.
  re::EmulatorConfig f;
  f.specimen_request = {"loam", "--texture", 20.0, "--water"};
  f.soil.adhesive_n = 0.5;
  f.adhesive_n_given = true;
  f.resolve_specimen();
  EXPECT_DOUBLE_EQ(f.soil.adhesive_n, 0.5);
  EXPECT_DOUBLE_EQ(f.soil.compressive_n_at_ref, 72.768);
}

TEST(Config, SpecimenErrorsNameTheKeyAndTheAllowedValues) {
  std::string e = error_of("[soil]\ntexture = \"clay\"\nwater-pct = 15\n");
  EXPECT_NE(e.find(":2: 'soil.texture'"), std::string::npos) << e;
  EXPECT_NE(e.find("sandy loam, sandy clay loam, loam"), std::string::npos) << e;
  e = error_of("[soil]\ntexture = \"loam\"\nwater-pct = 30\n");
  EXPECT_NE(e.find(":3: 'soil.water-pct'"), std::string::npos) << e;
  EXPECT_NE(e.find("outside 10-25 %"), std::string::npos) << e;
  e = error_of("[soil]\ntexture = \"loam\"\n");
  EXPECT_NE(e.find("'soil.texture' needs a water content"), std::string::npos) << e;
  e = error_of("[soil]\nwater-pct = 20\n");
  EXPECT_NE(e.find("'soil.water-pct' needs a texture"), std::string::npos) << e;
  e = error_of("[soil]\nrate-exponent = -1\n");
  EXPECT_EQ(e, "no exception");  // apply + resolve do not validate; validate() does:
  EXPECT_THROW(resolved("[soil]\nrate-exponent = -1\n").validate(), std::invalid_argument);
  try {
    resolved("[soil]\nadhesion-rate-per-decade = 1.5\n").validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("'adhesion-rate-per-decade' must be -1 to 1"), std::string::npos) << x.what();
  }
  // A flag's name, when the water content came from a flag.
  re::EmulatorConfig f;
  f.specimen_request = {"loam", "--texture", 26.0, "--water"};
  try {
    f.resolve_specimen();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& x) {
    EXPECT_EQ(std::string(x.what()).rfind("--water: water content 26 %", 0), 0u) << x.what();
  }
}
