// daq::probe_port against the real rig-emulate: the emulated indicator is found at every
// rate (--baud, menu 2203) and frame format (--format, menu 2206) the emulator offers, in
// stream and command mode (menu 2207), and the emulated stand answers its status query
// without ever receiving a motion or setting command.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <regex>

#include "emulator_process.hpp"
#include "rig/daq/probe.hpp"

using namespace rig::daq;
using emu_test::EmulatorProcess;

namespace {

const int kBauds[] = {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200};
const char* const kFormats[] = {"cas22", "cas10", "and18"};

// What the stand received, from its debug log ("stand: received \"...\""), escapes undone.
std::string stand_received(const EmulatorProcess& emu) {
  std::string all;
  const std::string log = emu.stderr_text();
  const std::regex re("stand: received \"((?:[^\"\\\\]|\\\\.)*)\"");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string s = (*it)[1];
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] != '\\' || i + 1 == s.size()) {
        all += s[i];
        continue;
      }
      const char e = s[++i];
      all += e == 'r' ? '\r' : e == 'n' ? '\n' : e;
    }
  }
  return all;
}

void expect_indicator(const ProbeResult& r, int baud, const std::string& format, IndicatorMode mode) {
  const std::string what = std::to_string(baud) + " " + format + " " + std::string(to_string(mode));
  ASSERT_EQ(r.outcome, ProbeOutcome::indicator) << what << ": " << to_string(r.outcome);
  ASSERT_TRUE(r.indicator);
  EXPECT_EQ(r.indicator->baud, baud) << what;
  EXPECT_EQ(to_string(r.indicator->format), format) << what;
  EXPECT_EQ(r.indicator->mode, mode) << what;
  ASSERT_TRUE(r.indicator->sample) << what;
  EXPECT_TRUE(r.indicator->sample->weight) << what;
  EXPECT_LT(r.took, std::chrono::milliseconds(2500)) << what;
  std::printf("probe %-6d %-5s %-7s %5lld ms, %zu rates tried\n", baud, format.c_str(),
              std::string(to_string(mode)).c_str(), static_cast<long long>(r.took.count()), r.tried.size());
}

}  // namespace

TEST(ProbeEmulator, StreamIndicatorAtEveryRateAndFormat) {
  for (int baud : kBauds) {
    for (const char* format : kFormats) {
      EmulatorProcess emu({"--baud", std::to_string(baud), "--format", format, "--line-check"});
      expect_indicator(probe_port(emu.indicator_link), baud, format, IndicatorMode::stream);
    }
  }
}

TEST(ProbeEmulator, CommandIndicatorAtEveryRateAndFormat) {
  // Every rate, the formats taken in turn (all three at 9600): a command-mode indicator is
  // silent at a wrong rate, so each wrong rate costs the whole window.
  int i = 0;
  for (int baud : kBauds) {
    const std::string format = kFormats[i++ % 3];
    EmulatorProcess emu({"--baud", std::to_string(baud), "--format", format, "--mode", "command", "--line-check"});
    expect_indicator(probe_port(emu.indicator_link), baud, format, IndicatorMode::command);
  }
  for (const char* format : kFormats) {
    EmulatorProcess emu({"--format", format, "--mode", "command", "--device-id", "7", "--line-check"});
    ProbeOptions o;
    o.device_id = 7;
    const ProbeResult r = probe_port(emu.indicator_link, o);
    expect_indicator(r, 9600, format, IndicatorMode::command);
    EXPECT_EQ(r.indicator->device_id, 7);
  }
}

TEST(ProbeEmulator, StandAnswersItsStatusQueryAndIsNeverMoved) {
  EmulatorProcess emu({"--log-level", "debug"});
  const ProbeResult r = probe_port(emu.stand_link);
  ASSERT_EQ(r.outcome, ProbeOutcome::stand) << to_string(r.outcome);
  ASSERT_TRUE(r.stand);
  EXPECT_EQ(r.stand->baud, 9600);
  EXPECT_EQ(r.stand->protocol, "esm303");
  EXPECT_EQ(r.stand->identity, "esm303 status=SC travel=0.00 mm");
  EXPECT_LT(r.took, std::chrono::milliseconds(1000));
  // The indicator's port probed too: the stand must not answer there, nor be touched.
  EXPECT_EQ(probe_port(emu.indicator_link).outcome, ProbeOutcome::indicator);
  const auto status = nlohmann::json::parse(emu_test::control_request(emu.control, "status"));
  EXPECT_EQ(status["direction"], "stopped");
  EXPECT_EQ(status["absolute_travel_mm"], 0.0);
  EXPECT_EQ(status["travel_mm"], 0.0);
  EXPECT_EQ(status["speed_mm_min"], 100.0);
  EXPECT_EQ(status["stops_received"], 0);
  const std::string received = stand_received(emu);
  EXPECT_EQ(received, *probe_query(0) + "x");
  EXPECT_TRUE(probe_query_is_stand_safe(received)) << received;
}
