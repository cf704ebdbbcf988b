// Control-line parsing and the TOML configuration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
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
