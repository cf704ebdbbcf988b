// Serial faults by kind, on the emulators over real pseudo-terminals, adding
// to tests/e2e/faults_e2e_test.cpp (overload, silence, unplug + replug after a trial,
// mute and unplugged stand, garbage/truncation at 5 %):
//   - bursts of frames back to back: every frame the emulator sent during the trial is
//     stored;
//   - garbage and truncated frames at high rates (30 % each): the trial completes, no
//     garbage becomes a sample, every intact frame is stored, the peaks are right;
//   - both ports vanish between trials and come back: rigd reconnects by itself, refuses
//     a start meanwhile, and the next trial completes;
//   - the indicator port vanishes mid-trial and comes straight back: the trial aborts,
//     keeps its partial data and is not resumed (no sample added after the abort, rigd
//     idle), and rigd reconnects;
//   - the stand port vanishes mid-trial: the stop written to it fails, which is logged,
//     not a crash.
#include <fstream>
#include <thread>

#include "reliability.hpp"
#include "rig/test/files.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
// Frames in flight when the trial starts and ends: sent by the emulator but not yet
// (or no longer) part of a trial. 200 frames/s, rigd's read_hold (20 ms: the frames of a
// read may have been sent up to then) and a few ms each side.
constexpr std::int64_t kEdgeFrames = 6;
}  // namespace

class SerialFault : public RigTest {
 protected:
  void SetUp() override {
    RigTest::SetUp();
    spec_ = 0;
  }
  void bring_up(const std::string& emu_extra = "") {
    start_emulator(std::string(kEmulator) + emu_extra);
    start_daemon(kDaemon);
    wait_connected();
    spec_ = add_specimen();
    add_method(short_method());
  }
  // The frames the emulator put on the wire (sent, of which truncated) while the trial
  // ran: counted from the "started" reply to the "finished" event.
  struct Wire {
    std::int64_t sent = 0, truncated = 0, garbage_bytes = 0;
  };
  static Wire wire(const json& s) {
    return {s.value("frames_sent", 0L), s.value("frames_truncated", 0L), s.value("garbage_bytes", 0L)};
  }
  db::Id spec_;
};

TEST_F(SerialFault, BurstsOfFramesAreAllStored) {
  bring_up();
  int bursts = 0;
  const Wire w0 = wire(emu_status());
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    // A burst of 200 frames at each phase change and on every 4th live sample.
    if (ev.value("event", "") == "phase" || (ev.value("event", "") == "sample" && bursts % 4 == 0)) {
      emu("burst 200");
      ++bursts;
    } else if (ev.value("event", "") == "sample") {
      ++bursts;
    }
  }, 60s);
  const Wire w1 = wire(emu_status());
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  const auto c = read_counts(db_path_, fin.value("trial_id", 0L));
  const std::int64_t sent = w1.sent - w0.sent;
  std::printf("bursts: %d burst request(s) of 200 frames; emulator sent %lld frames in the trial window, "
              "%lld stored\n", bursts / 4 + 1, static_cast<long long>(sent), static_cast<long long>(c.force));
  EXPECT_GE(c.force, sent - 2 * kEdgeFrames - 200);  // a burst may straddle the start or the end
  EXPECT_LE(c.force, sent + kEdgeFrames);  // sent before the window, read after the start
  EXPECT_EQ(c.force_max_seq + 1, c.force);
}

TEST_F(SerialFault, GarbageAndTruncationAtHighRates) {
  bring_up("[faults]\ngarbage = 0.3\ntruncate = 0.3\n");
  const Wire w0 = wire(emu_status());
  json fin = start_and_follow(spec_, "rel-short", {}, 60s);
  const Wire w1 = wire(emu_status());
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  const auto id = fin.value("trial_id", 0L);
  const auto c = read_counts(db_path_, id);
  const std::int64_t sent = w1.sent - w0.sent, truncated = w1.truncated - w0.truncated;
  const std::int64_t intact = sent - truncated;
  std::printf("garbage/truncation at 30 %%: %lld frames sent, %lld truncated, %lld garbage bytes; %lld stored "
              "(intact: %lld)\n", static_cast<long long>(sent), static_cast<long long>(truncated),
              static_cast<long long>(w1.garbage_bytes - w0.garbage_bytes), static_cast<long long>(c.force),
              static_cast<long long>(intact));
  EXPECT_GT(truncated, sent / 5);
  // Every intact frame is stored; a garbage byte run may swallow the frame it touches,
  // and the resync after a truncated frame may cost the next one: allow 1 % of frames.
  EXPECT_GE(c.force, intact - intact / 100 - 2 * kEdgeFrames);
  EXPECT_LE(c.force, intact + kEdgeFrames);
  // No garbage became a sample: every stored force lies in the law's range (6 mm into
  // 4 N/mm soil: 24 N, plus noise and the overshoot), with no NaN.
  SQLite::Database db(db_path_, SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT min(force_n), max(force_n), sum(force_n IS NULL) FROM force_samples WHERE trial_id = ?");
  q.bind(1, id);
  ASSERT_TRUE(q.executeStep());
  EXPECT_GT(q.getColumn(0).getDouble(), -5.0);
  EXPECT_LT(q.getColumn(1).getDouble(), 40.0);
  EXPECT_EQ(q.getColumn(2).getInt(), 0);
  EXPECT_NEAR(fin.value("adhesive_n", 0.0), 1.5, 0.5) << fin.dump();
}

TEST_F(SerialFault, PortsVanishBetweenTrialsAndRigdReconnectsByItself) {
  bring_up();
  int cycles = 0;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(emu("unplug indicator"), "ok");
    ASSERT_EQ(emu("unplug stand"), "ok");
    json s;
    for (int j = 0; j < 50; ++j) {
      s = status();
      if (!s["indicator"].value("connected", true) && !s["stand"].value("connected", true)) break;
      std::this_thread::sleep_for(50ms);
    }
    EXPECT_FALSE(s["indicator"].value("connected", true)) << s.dump();
    EXPECT_FALSE(s["stand"].value("connected", true)) << s.dump();
    json refused = start(spec_, "rel-short");
    EXPECT_FALSE(refused.value("ok", true)) << refused.dump();
    EXPECT_NE(refused.value("error", "").find("not connected"), std::string::npos) << refused.dump();
    EXPECT_EQ(emu_status().value("direction", ""), "stopped");  // the refusal moved nothing
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(emu("replug indicator"), "ok");
    ASSERT_EQ(emu("replug stand"), "ok");
    wait_connected();
    json fin = start_and_follow(spec_, "rel-short", {}, 60s);
    EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
    ++cycles;
  }
  std::printf("ports vanished between trials and came back: %d times, each followed by a completed trial\n", cycles);
}

TEST_F(SerialFault, IndicatorVanishesMidTrialAbortsKeepsDataAndNeverResumes) {
  bring_up();
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    if (ev.value("event", "") == "phase" && ev.value("phase", "") == "penetration") {
      std::this_thread::sleep_for(200ms);
      emu("unplug indicator");
      std::this_thread::sleep_for(100ms);
      emu("replug indicator");  // back at once: must not revive the trial
    }
  }, 60s);
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_NE(fin.value("reason", "").find("indicator"), std::string::npos) << fin.dump();
  const auto id = fin.value("trial_id", 0L);
  wait_connected();  // reconnected by itself
  const auto c1 = read_counts(db_path_, id);
  std::this_thread::sleep_for(1500ms);  // frames flow again, the stand answers again
  const auto c2 = read_counts(db_path_, id);
  EXPECT_GT(c1.force, 0);
  EXPECT_EQ(c1.force, c2.force) << "samples were added to an aborted trial";
  EXPECT_EQ(c1.position, c2.position);
  EXPECT_EQ(c2.status, "aborted");
  json s = status();
  EXPECT_EQ(s.value("state", ""), "idle") << s.dump();
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
}

TEST_F(SerialFault, StopToAVanishedStandIsALoggedErrorNotACrash) {
  bring_up();
  json fin = start_and_follow(spec_, "rel-short", [&](const json& ev) {
    if (ev.value("event", "") == "phase" && ev.value("phase", "") == "penetration") {
      emu("unplug stand");
      // The indicator keeps streaming: an abort now writes a stop to the vanished port.
      cli::ControlClient c(socket_path_);
      c.request({{"cmd", "abort"}, {"reason", "operator, stand unplugged"}});
    }
  }, 60s);
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_TRUE(rigd_->running());
  EXPECT_TRUE(status().value("ok", false));
  // rigd logs to stdout (spdlog's console sink), the fixture's pipe: drain it.
  std::string log = read_file(dir_ / "rigd.log");
  while (auto l = rigd_->read_line(300ms)) log += *l + "\n";
  EXPECT_NE(log.find("stand"), std::string::npos);
  EXPECT_TRUE(log.find("stop failed") != std::string::npos || log.find("stand fault") != std::string::npos) << log;
  for (const char* what : {"stop failed", "stand fault"})
    if (auto at = log.find(what); at != std::string::npos)
      std::printf("vanished stand: rigd logged: %s\n", log.substr(at, log.find('\n', at) - at).c_str());
  ASSERT_EQ(emu("replug stand"), "ok");
  wait_connected();
  // The stand fault came first: no retreat, the cone stays in the soil and a start is
  // refused below the contact point until `rig stand return`.
  json refused = start(spec_, "rel-short");
  EXPECT_NE(refused.value("error", "").find("rig stand return"), std::string::npos) << refused.dump();
  {
    cli::ControlClient c(socket_path_);
    c.request({{"cmd", "subscribe"}});
    json r = c.request({{"cmd", "stand"}, {"action", "return"}, {"speed_mm_min", 300.0}});
    ASSERT_TRUE(r.value("ok", false)) << r.dump();
    for (int i = 0; i < 60; ++i)
      if (auto ev = c.next(500); ev && ev->value("event", "") == "stand") break;
  }
  std::this_thread::sleep_for(200ms);
  json next = start_and_follow(spec_, "rel-short", {}, 60s);
  EXPECT_EQ(next.value("status", ""), "completed") << next.dump();
}
