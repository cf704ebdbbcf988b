// The real rig-emulate's indicator port, read with plain termios: frame bytes, formats,
// command mode and frame rates.
#include <gtest/gtest.h>

#include <regex>
#include <thread>

#include "emulator_process.hpp"

using namespace emu_test;

TEST(EmulatorIndicator, PrintsPortsAndReady) {
  EmulatorProcess emu({});
  ASSERT_EQ(emu.lines.size(), 3u);  // one line per port, then READY
  EXPECT_EQ(emu.lines[1].rfind("stand pty=/dev/pts/", 0), 0u) << emu.lines[1];
  EXPECT_EQ(emu.lines.back(), "READY indicator=" + emu.indicator_link + " stand=" + emu.stand_link +
                                  " control=" + emu.control);
  EXPECT_EQ(emu.lines[0].rfind("indicator pty=/dev/pts/", 0), 0u) << emu.lines[0];
  EXPECT_TRUE(std::filesystem::is_symlink(emu.indicator_link));
  EXPECT_TRUE(std::filesystem::is_symlink(emu.stand_link));
}

TEST(EmulatorIndicator, Cas22FramesAreByteExact) {
  EmulatorProcess emu({"--device-id", "44", "--baud", "115200"});
  Serial ind(emu.indicator_link);
  const std::string bytes = ind.read_for(0.5);
  std::size_t junk = 0;
  const auto frames = cas22_frames(bytes, &junk);
  ASSERT_GE(frames.size(), 20u);  // 100 frames/s from the A/D
  EXPECT_EQ(junk, 0u);
  const std::regex weight(R"( *-?\d+\.\d\d)");
  for (const auto& f : frames) {
    ASSERT_EQ(f.size(), 22u);
    EXPECT_TRUE(f.substr(0, 2) == "ST" || f.substr(0, 2) == "US");
    EXPECT_EQ(f.substr(3, 2), "GS");
    EXPECT_EQ(static_cast<unsigned char>(f[6]), 0x2C);  // device id 44, a ','
    const auto lamp = static_cast<unsigned char>(f[7]);
    EXPECT_TRUE(lamp & 0x80);
    EXPECT_EQ((lamp & 0x40) != 0, f.substr(0, 2) == "ST");
    EXPECT_TRUE(std::regex_match(f.substr(9, 8), weight)) << f.substr(9, 8);
    EXPECT_EQ(f.substr(17, 3), " kg");
    EXPECT_NEAR(weight_of(f.substr(9, 8)), 0.0, 4 * 0.02);  // no load: noise of ~half a division
    EXPECT_EQ((lamp & 0x01) != 0, weight_of(f.substr(9, 8)) == 0.0);
  }
}

TEST(EmulatorIndicator, ZeroPaddingGrams) {
  EmulatorProcess emu({"--padding", "zero", "--unit", "g", "--baud", "115200"});
  Serial ind(emu.indicator_link);
  const auto frames = cas22_frames(ind.read_for(0.3));
  ASSERT_GE(frames.size(), 5u);
  const std::regex weight(R"(-?\d+)");
  for (const auto& f : frames) {
    EXPECT_TRUE(std::regex_match(f.substr(9, 8), weight)) << f.substr(9, 8);
    EXPECT_TRUE(f[9] == '0' || f[9] == '-') << f;
    EXPECT_EQ(f.substr(18, 2), " g");
  }
}

TEST(EmulatorIndicator, Cas10AndAnd18) {
  EmulatorProcess cas10({"--format", "cas10", "--baud", "115200"});
  EmulatorProcess and18({"--format", "and18", "--padding", "zero", "--baud", "115200"});
  Serial a(cas10.indicator_link), b(and18.indicator_link);
  const std::string s10 = a.read_for(0.3), s18 = b.read_for(0.3);
  ASSERT_GE(s10.size(), 100u);
  ASSERT_EQ(s10.size() % 10, 0u);
  for (std::size_t i = 0; i < s10.size(); i += 10) {
    EXPECT_TRUE(std::regex_match(s10.substr(i, 8), std::regex(R"( *-?\d+\.\d\d)"))) << s10.substr(i, 10);
    EXPECT_EQ(s10.substr(i + 8, 2), "\r\n");
  }
  ASSERT_GE(s18.size(), 180u);
  ASSERT_EQ(s18.size() % 18, 0u);
  for (std::size_t i = 0; i < s18.size(); i += 18) {
    const std::string f = s18.substr(i, 18);
    EXPECT_TRUE(std::regex_match(f, std::regex(R"((ST|US),GS,(-\d{4}\.\d\d|\d{5}\.\d\d)kg\r\n)"))) << f;
  }
}

TEST(EmulatorIndicator, CommandModeType1) {
  EmulatorProcess emu({"--mode", "command", "--device-id", "7", "--surface-mm", "0", "--baud", "115200"});
  Serial ind(emu.indicator_link), stand(emu.stand_link);
  EXPECT_EQ(ind.read_for(0.3), "");  // nothing unless asked
  const std::string frame = ind.ask("07RW\r\n");
  ASSERT_EQ(frame.size(), 22u) << frame;
  EXPECT_EQ(static_cast<unsigned char>(frame[6]), 7);
  EXPECT_EQ(ind.ask("07MZ\r\n"), "07MZ\r\n");
  EXPECT_EQ(ind.ask("07MT\r\n"), "07MT\r\n");
  EXPECT_EQ(ind.ask("07RW\r\n").substr(3, 2), "NT");
  EXPECT_EQ(ind.ask("07XY\r\n"), "?\r\n");
  EXPECT_EQ(ind.ask("hello\r\n"), "?\r\n");
  ind.write("08RW\r\n");  // another device's address: silence
  EXPECT_EQ(ind.read_for(0.2), "");
  // Push the cone into the soil quickly: the force changes ~20 N/s, so zero cannot execute.
  stand.write("e1000.0d");
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(ind.ask("07MZ\r\n"), "!\r\n");
  EXPECT_EQ(ind.ask("07RW\r\n").substr(0, 2), "US");
  stand.write("s");
}

TEST(EmulatorIndicator, FrameRateFollowsIntervalAdcAndBaud) {
  struct Case {
    std::vector<std::string> args;
    double expected_per_s;
  };
  const std::vector<Case> cases{
      {{"--interval", "5", "--baud", "115200"}, 20.0},              // menu 2202: 50 ms
      {{"--adc-rate", "40", "--baud", "115200"}, 40.0},             // interval 0: the A/D rate
      {{"--adc-rate", "200", "--baud", "1200"}, 1200.0 / 10 / 22},  // the line: 5.45 frames/s
  };
  std::vector<std::unique_ptr<EmulatorProcess>> emus;
  for (const auto& c : cases) emus.push_back(std::make_unique<EmulatorProcess>(c.args));
  std::vector<std::size_t> counts(cases.size());
  std::vector<std::thread> readers;
  constexpr double kSeconds = 2.0;
  for (std::size_t i = 0; i < cases.size(); ++i)
    readers.emplace_back([&, i] {
      Serial s(emus[i]->indicator_link);
      counts[i] = cas22_frames(s.read_for(kSeconds)).size();
    });
  for (auto& t : readers) t.join();
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_NEAR(counts[i] / kSeconds, cases[i].expected_per_s, 0.2 * cases[i].expected_per_s) << "case " << i;
}
