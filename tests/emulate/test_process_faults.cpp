// Faults on request through the control socket, and the process life cycle.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "emulator_process.hpp"

using namespace emu_test;

TEST(EmulatorFaults, GarbageTruncateDrop) {
  EmulatorProcess emu({"--baud", "115200", "--interval", "2"});  // 50 frames/s
  Serial ind(emu.indicator_link);
  ASSERT_EQ(control_request(emu.control, "garbage 1"), "ok");
  std::size_t junk = 0;
  auto frames = cas22_frames(ind.read_for(0.4), &junk);
  EXPECT_GE(frames.size(), 10u);  // the frames are still there ...
  EXPECT_GT(junk, frames.size());  // ... with 1-8 random bytes before each
  ASSERT_EQ(control_request(emu.control, "garbage 0"), "ok");
  ASSERT_EQ(control_request(emu.control, "truncate 1"), "ok");
  ind.read_for(0.05);
  frames = cas22_frames(ind.read_for(0.4), &junk);
  EXPECT_EQ(frames.size(), 0u);
  EXPECT_GT(junk, 10u);
  ASSERT_EQ(control_request(emu.control, "truncate 0"), "ok");
  ASSERT_EQ(control_request(emu.control, "drop 0.5"), "ok");
  ind.read_for(0.05);
  frames = cas22_frames(ind.read_for(1.0), &junk);
  EXPECT_EQ(junk, 0u);
  EXPECT_GE(frames.size(), 12u);  // binomial(50, 0.5): 25 +- 3.5
  EXPECT_LE(frames.size(), 38u);
  const auto st = nlohmann::json::parse(control_request(emu.control, "status"));
  EXPECT_GT(st["garbage_bytes"].get<int>(), 0);
  EXPECT_GT(st["frames_truncated"].get<int>(), 0);
  EXPECT_GT(st["frames_dropped"].get<int>(), 0);
}

TEST(EmulatorFaults, BurstOverloadSilence) {
  EmulatorProcess emu({"--baud", "115200", "--interval", "50"});  // factory setting: 2 frames/s
  Serial ind(emu.indicator_link);
  ind.read_for(0.1);
  ASSERT_EQ(control_request(emu.control, "burst 20"), "ok");
  EXPECT_GE(cas22_frames(ind.read_for(1.0)).size(), 20u);  // at the next transmission, <= 0.5 s away
  ASSERT_EQ(control_request(emu.control, "overload on"), "ok");
  auto frames = cas22_frames(ind.read_for(0.6));
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().substr(0, 2), "OL");
  ASSERT_EQ(control_request(emu.control, "overload off"), "ok");
  ASSERT_EQ(control_request(emu.control, "silence on"), "ok");
  ind.read_for(0.05);
  EXPECT_EQ(ind.read_for(1.1), "");
  ASSERT_EQ(control_request(emu.control, "silence off"), "ok");
  frames = cas22_frames(ind.read_for(0.6));
  ASSERT_FALSE(frames.empty());
  EXPECT_NE(frames.back().substr(0, 2), "OL");
}

TEST(EmulatorFaults, BurstAsStartupFlagWaitsForTheReader) {
  EmulatorProcess emu({"--burst", "30", "--baud", "115200", "--interval", "50"});
  std::this_thread::sleep_for(200ms);  // nobody reading yet: the burst stays pending
  Serial ind(emu.indicator_link);
  EXPECT_GE(cas22_frames(ind.read_for(1.0)).size(), 30u);
}

TEST(EmulatorFaults, UnplugGivesHangupAndReplugBringsTheLinkBack) {
  EmulatorProcess emu({"--baud", "115200"});
  auto ind = std::make_unique<Serial>(emu.indicator_link);
  ASSERT_FALSE(cas22_frames(ind->read_for(0.2)).empty());
  ASSERT_EQ(control_request(emu.control, "unplug indicator"), "ok");
  pollfd p{ind->fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  EXPECT_TRUE(p.revents & POLLHUP);
  char buf[64];
  ssize_t n;
  while ((n = ::read(ind->fd(), buf, sizeof buf)) > 0) {  // drain what was in flight
  }
  EXPECT_TRUE(n == 0 || errno == EIO) << std::strerror(errno);
  EXPECT_EQ(::write(ind->fd(), "00RW\r\n", 6), -1);
  EXPECT_EQ(errno, EIO);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(emu.indicator_link)));
  EXPECT_EQ(control_request(emu.control, "unplug indicator"), "error indicator is not plugged in");

  ASSERT_EQ(control_request(emu.control, "replug indicator"), "ok");
  ASSERT_TRUE(std::filesystem::is_symlink(emu.indicator_link));
  ind = std::make_unique<Serial>(emu.indicator_link);
  EXPECT_FALSE(cas22_frames(ind->read_for(0.2)).empty());
  const auto st = nlohmann::json::parse(control_request(emu.control, "status"));
  EXPECT_TRUE(st["indicator"]["plugged"].get<bool>());
  EXPECT_EQ(std::filesystem::read_symlink(emu.indicator_link).string(), st["indicator"]["pty"].get<std::string>());
}

TEST(EmulatorFaults, MutedStandKeepsMoving) {
  EmulatorProcess emu({});
  Serial stand(emu.stand_link);
  stand.write("e0600.0d");
  ASSERT_EQ(stand.ask("p"), "DC\r\n");
  ASSERT_EQ(control_request(emu.control, "stand-mute on"), "ok");
  EXPECT_EQ(stand.ask("x", 0.3), "");  // no answer
  stand.write("s");                    // ignored
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(control_request(emu.control, "stand-mute off"), "ok");
  EXPECT_EQ(stand.ask("p"), "DC\r\n");  // still going down
  stand.write("s");
  const auto st = nlohmann::json::parse(control_request(emu.control, "status"));
  EXPECT_LT(st["travel_mm"].get<double>(), -5.0);  // >= 0.6 s at 10 mm/s
}

TEST(EmulatorControl, StatusSetAndErrors) {
  EmulatorProcess emu({});
  auto st = nlohmann::json::parse(control_request(emu.control, "status"));
  for (const char* k : {"travel_mm", "speed_mm_min", "direction", "force_n", "frames_sent", "faults", "soil"})
    EXPECT_TRUE(st.contains(k)) << k;
  EXPECT_EQ(st["direction"], "stopped");
  EXPECT_DOUBLE_EQ(st["soil"]["adhesive-n"].get<double>(), 1.5);
  EXPECT_EQ(control_request(emu.control, "set adhesive-n 2.2"), "ok");
  EXPECT_EQ(control_request(emu.control, "set noise-steps 0"), "ok");
  st = nlohmann::json::parse(control_request(emu.control, "status"));
  EXPECT_DOUBLE_EQ(st["soil"]["adhesive-n"].get<double>(), 2.2);
  EXPECT_EQ(control_request(emu.control, "set unload-mm -1").rfind("error ", 0), 0u);
  EXPECT_EQ(control_request(emu.control, "set colour 3").rfind("error ", 0), 0u);
  EXPECT_EQ(control_request(emu.control, "garbage lots").rfind("error ", 0), 0u);
  EXPECT_EQ(control_request(emu.control, "help").rfind("commands:", 0), 0u);
}

TEST(EmulatorLifecycle, AbsentUntilThenPresent) {
  EmulatorProcess emu({"--indicator-absent-until", "0.8", "--baud", "115200"});
  EXPECT_EQ(emu.ready["indicator"], emu.indicator_link);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(emu.indicator_link)));
  EXPECT_TRUE(std::filesystem::is_symlink(emu.stand_link));
  const auto t0 = Clock::now();
  while (!std::filesystem::is_symlink(emu.indicator_link) && seconds_since(t0) < 3.0)
    std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(std::filesystem::is_symlink(emu.indicator_link));
  EXPECT_GT(seconds_since(t0), 0.4);
  Serial ind(emu.indicator_link);
  EXPECT_FALSE(cas22_frames(ind.read_for(0.2)).empty());
}

TEST(EmulatorLifecycle, DurationAndSigtermExitCleanly) {
  EmulatorProcess timed({"--duration", "0.5"});
  ASSERT_TRUE(timed.wait_exit(3.0));
  EXPECT_TRUE(WIFEXITED(timed.exit_status));
  EXPECT_EQ(WEXITSTATUS(timed.exit_status), 0);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(timed.indicator_link)));

  EmulatorProcess emu({});
  emu.terminate();
  ASSERT_TRUE(emu.wait_exit(3.0));
  EXPECT_TRUE(WIFEXITED(emu.exit_status));
  EXPECT_EQ(WEXITSTATUS(emu.exit_status), 0);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(emu.stand_link)));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(emu.control)));
}

TEST(EmulatorLifecycle, BadSettingsFailAtStartupNamingTheKey) {
  EmulatorProcess bad_flag({"--format", "cas99"}, /*wait_ready=*/false);
  ASSERT_TRUE(bad_flag.wait_exit(3.0));
  EXPECT_NE(WEXITSTATUS(bad_flag.exit_status), 0);
  EXPECT_NE(bad_flag.stderr_text().find("cas99"), std::string::npos) << bad_flag.stderr_text();

  EmulatorProcess bad_baud({"--baud", "9601"}, false);
  ASSERT_TRUE(bad_baud.wait_exit(3.0));
  EXPECT_NE(WEXITSTATUS(bad_baud.exit_status), 0);
  EXPECT_NE(bad_baud.stderr_text().find("9601"), std::string::npos) << bad_baud.stderr_text();
}
