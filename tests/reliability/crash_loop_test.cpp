// The crash loop: a trial on the emulated instruments, rigd killed with
// SIGKILL at a random moment of it, restarted; RIG_CRASH_KILLS times (default 50, CI).
// After each kill:
//   - PRAGMA integrity_check is "ok";
//   - every sample committed before the kill (counted by an outside reader just before
//     SIGKILL) is still there after the kill and after the restart, with no gap in seq;
//   - when rigd comes back, the interrupted trial is aborted with reason "daemon restart"
//     and the stand, which kept moving while no daemon ran, has been told to stop;
//   - every 5th restart is itself killed at a random moment of rigd's start-up, and the
//     same holds after it;
//   - the uncommitted window, kill time minus the host time of the last stored force
//     sample, stays within 250 ms (the store's goal: committed no later than 250 ms
//     after arrival) for 95 % of the kills and within 2 s for every one (see kWindowGoalMs).
//     Median and maximum are printed, and every kill over the goal.
// RIG_CRASH_SEED picks the moments (default: a fixed seed, printed, so a failure repeats).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <thread>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
// rigd commits every commit_interval_ms / 2 (SampleWriter); the goal is 250 ms. The
// window also holds the time rigd was not scheduled at all (then the frames wait in the
// pty and arrive together): on a loaded CI machine a few kills may exceed the goal, so
// the test asserts the goal for 95 % of the kills and a hard limit for every one.
constexpr double kWindowGoalMs = 250.0;
constexpr double kWindowLimitMs = 2000.0;
constexpr double kWindowGoalShare = 0.95;
}  // namespace

class CrashLoop : public ReliabilityTest {
 protected:
  // The stand has stopped (what rigd tells it on start-up); polls up to 2 s.
  bool stand_stopped() {
    for (int i = 0; i < 40; ++i) {
      if (emu_status().value("direction", "") == "stopped") return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }
  // A start, retried while rigd is still measuring the frame rate after a restart.
  json start_when_ready(db::Id spec, const std::string& method) {
    json r;
    for (int i = 0; i < 50; ++i) {
      r = start(spec, method);
      if (r.value("ok", false)) return r;
      std::this_thread::sleep_for(100ms);
    }
    return r;
  }
};

TEST_F(CrashLoop, SigkillAtRandomMomentsOfATrialLosesNothingCommitted) {
  const int kills = env_int("RIG_CRASH_KILLS", 50);
  // A loop of no kills would pass without testing anything.
  ASSERT_GT(kills, 0) << "RIG_CRASH_KILLS must be at least 1";
  const unsigned seed = static_cast<unsigned>(env_int("RIG_CRASH_SEED", 20261212));
  std::mt19937 rng(seed);
  // Trial length with short_method(): ~0.6 s approach, 0.7 s in, 1.2+ s out, return.
  std::uniform_int_distribution<int> moment_ms(30, 2800);
  std::uniform_int_distribution<int> startup_ms(0, 150);  // rigd is serving after ~50-100 ms
  int startup_kills = 0;
  std::printf("crash loop: %d kills, seed %u (RIG_CRASH_KILLS, RIG_CRASH_SEED)\n", kills, seed);

  start_emulator(kEmulator);
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());

  int aborted_on_restart = 0, completed_before_kill = 0, moving_at_kill = 0, told_to_stop = 0;
  std::int64_t committed_force_total = 0, lost_committed = 0;
  std::vector<double> window_ms, p99s_ms;
  std::map<std::string, int> phase_at_kill, aborted_before_kill;
  for (int k = 0; k < kills && !HasFatalFailure(); ++k) {
    place_soil_below_crosshead();
    json r = start_when_ready(spec, "rel-short");
    ASSERT_TRUE(r.value("ok", false)) << "kill " << k << ": start refused: " << r.dump();
    const std::int64_t id = r.value("trial_id", 0L);

    std::this_thread::sleep_for(std::chrono::milliseconds(moment_ms(rng)));
    // rigd's own figure, frame arrival -> commit (p99 over this daemon's life): tells a
    // slow commit from a daemon that was not scheduled to read its frames at all.
    const double p99_ms = status()["storage"].value("commit_p99_ms", 0.0);
    p99s_ms.push_back(p99_ms);
    const Counts before = read_counts(db_path_, id);  // committed, as an outside reader sees it
    const std::int64_t t_kill = mono_ns();
    rigd_->signal(SIGKILL);
    ASSERT_TRUE(rigd_->wait(5s)) << "kill " << k << ": rigd did not die";
    rigd_.reset();
    if (emu_status().value("direction", "") != "stopped") ++moving_at_kill;

    const std::string ic = integrity_check(db_path_);
    EXPECT_EQ(ic, "ok") << "kill " << k;
    const Counts after = read_counts(db_path_, id);
    EXPECT_GE(after.force, before.force) << "kill " << k;
    EXPECT_GE(after.position, before.position) << "kill " << k;
    EXPECT_GE(after.phase, before.phase) << "kill " << k;
    lost_committed += std::max<std::int64_t>(0, before.force - after.force) +
                      std::max<std::int64_t>(0, before.position - after.position);
    EXPECT_EQ(after.force_max_seq + 1, after.force) << "kill " << k << ": a gap in the force samples";
    EXPECT_EQ(after.position_max_seq + 1, after.position) << "kill " << k << ": a gap in the positions";
    const std::string phase = last_phase(db_path_, id);
    ++phase_at_kill[after.status != "running" ? "after the trial ended" : (phase.empty() ? "before approach" : phase)];
    if (after.status == "running" && after.force > 0) {
      window_ms.push_back((t_kill - after.last_force_mono_ns) * 1e-6);
      EXPECT_LE(window_ms.back(), kWindowLimitMs) << "kill " << k << ": uncommitted window";
      if (window_ms.back() > kWindowGoalMs)
        std::printf("crash loop: kill %d: uncommitted window %.1f ms (over the goal); rigd's arrival->commit p99 "
                    "just before: %.1f ms\n", k, window_ms.back(), p99_ms);
    }
    // A trial may also have ended before the kill: completed, or aborted by a safety
    // cause of its own (on a loaded machine the stand's reply can miss its 200 ms);
    // then the restart must leave it exactly as it was.
    if (after.status == "completed") ++completed_before_kill;
    else if (after.status == "aborted") ++aborted_before_kill[after.reason];
    else EXPECT_EQ(after.status, "running") << "kill " << k;

    // Every 5th time, also kill the restarting daemon during its start-up (opening and
    // checking the database, marking the trial aborted, binding the socket).
    if (k % 5 == 4) {
      const auto cfg = write_daemon_config(kDaemon);
      rigd_ = std::make_unique<Child>(std::vector<std::string>{RIGD_BIN, "--config", cfg}, (dir_ / "rigd.log").string());
      std::this_thread::sleep_for(std::chrono::milliseconds(startup_ms(rng)));
      rigd_->signal(SIGKILL);
      ASSERT_TRUE(rigd_->wait(5s));
      rigd_.reset();
      ++startup_kills;
      EXPECT_EQ(integrity_check(db_path_), "ok") << "start-up kill after kill " << k;
      const Counts mid = read_counts(db_path_, id);
      EXPECT_EQ(mid.force, after.force) << "start-up kill after kill " << k;
      EXPECT_TRUE(mid.status == "running" || mid.status == after.status ||
                  (mid.status == "aborted" && mid.reason == "daemon restart")) << mid.status << " " << mid.reason;
    }
    start_daemon(kDaemon);
    const Counts restarted = read_counts(db_path_, id);
    EXPECT_EQ(restarted.force, after.force) << "kill " << k;
    EXPECT_EQ(restarted.position, after.position) << "kill " << k;
    committed_force_total += restarted.force;
    if (after.status == "running") {
      EXPECT_EQ(restarted.status, "aborted") << "kill " << k;
      EXPECT_EQ(restarted.reason, "daemon restart") << "kill " << k;
      if (restarted.status == "aborted" && restarted.reason == "daemon restart") ++aborted_on_restart;
    } else {
      EXPECT_EQ(restarted.status, after.status) << "kill " << k;
      EXPECT_EQ(restarted.reason, after.reason) << "kill " << k;
    }
    wait_connected();
    if (stand_stopped()) ++told_to_stop;
    else ADD_FAILURE() << "kill " << k << ": the stand is still moving after rigd came back: " << emu_status().dump();
  }

  std::sort(window_ms.begin(), window_ms.end());
  const double median = window_ms.empty() ? 0 : window_ms[window_ms.size() / 2];
  const double max = window_ms.empty() ? 0 : window_ms.back();
  std::printf("crash loop: %d kills survived; %d interrupted trials aborted on restart (daemon restart), "
              "%d had completed before the kill; stand moving at %d kills, stopped after every restart: %d/%d\n",
              kills, aborted_on_restart, completed_before_kill, moving_at_kill, told_to_stop, kills);
  std::printf("crash loop: %d more SIGKILLs during the restarting daemon's start-up\n", startup_kills);
  std::printf("crash loop: committed samples lost: %lld; force samples kept over all trials: %lld\n",
              static_cast<long long>(lost_committed), static_cast<long long>(committed_force_total));
  std::printf("crash loop: uncommitted window (kill - last stored force sample), %zu kills: median %.1f ms, "
              "max %.1f ms (goal <= %.0f ms)\n", window_ms.size(), median, max, kWindowGoalMs);
  std::sort(p99s_ms.begin(), p99s_ms.end());
  if (!p99s_ms.empty())
    std::printf("crash loop: rigd's arrival->commit p99 before each kill: median %.1f ms, max %.1f ms\n",
                p99s_ms[p99s_ms.size() / 2], p99s_ms.back());
  for (const auto& [p, n] : phase_at_kill) std::printf("crash loop: killed in %s: %d\n", p.c_str(), n);
  for (const auto& [r, n] : aborted_before_kill)
    std::printf("crash loop: trial aborted by rigd itself before the kill (%d): %s\n", n, r.c_str());
  RecordProperty("kills", kills);
  RecordProperty("committed_lost", static_cast<int>(lost_committed));
  RecordProperty("window_median_ms", static_cast<int>(median));
  RecordProperty("window_max_ms", static_cast<int>(max));
  EXPECT_EQ(lost_committed, 0);
  EXPECT_GT(aborted_on_restart, 0) << "no kill interrupted a running trial: nothing was tested";
  const auto within = std::count_if(window_ms.begin(), window_ms.end(), [](double w) { return w <= kWindowGoalMs; });
  std::printf("crash loop: %lld of %zu windows within the goal\n", static_cast<long long>(within), window_ms.size());
  EXPECT_GE(within, static_cast<long long>(kWindowGoalShare * static_cast<double>(window_ms.size())));
}
