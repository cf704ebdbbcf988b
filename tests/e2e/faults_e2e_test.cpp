// Every abort cause over the real ports: the right reason stored, motion stopped (then,
// unless the cause is an instrument fault, the retreat above the contact point), the
// samples received so far kept.
#include <chrono>
#include <thread>

#include "rig/test/rig_fixture.hpp"

using namespace rig;
using namespace rig::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
const char* kSoil =
    "[indicator]\nbaud = 115200\n"
    "[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n";

struct FaultCase {
  const char* name;
  const char* inject_phase;  // inject when this phase starts
  std::function<void(RigTest&)> inject;
  const char* reason;        // expected substring of the abort reason
};
}  // namespace

class FaultTest : public RigTest {
 protected:
  // Runs a trial, injects the fault at the start of `phase`, checks the abort.
  void run_fault(const std::string& phase, const std::function<void()>& inject, const std::string& reason,
                 const std::string& rigd_extra = "") {
    start_emulator(kSoil);
    start_daemon(rigd_extra);
    wait_connected();
    const auto spec = add_specimen();
    add_method(quick_method());
    bool injected = false;
    std::size_t samples_before = 0;
    json fin = start_and_follow(spec, "e2e-quick", [&](const json& ev) {
      if (!injected && ev.value("event", "") == "phase" && ev.value("phase", "") == phase) {
        std::this_thread::sleep_for(300ms);  // well into the phase
        samples_before = static_cast<std::size_t>(status()["trial"].value("force_samples", 0));
        injected = true;
        inject();
      }
    });
    ASSERT_TRUE(injected);
    EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
    EXPECT_NE(fin.value("reason", "").find(reason), std::string::npos) << fin.dump();
    trial_id_ = fin.value("trial_id", 0L);
    auto t = open_store()->trial(trial_id_);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->status, db::TrialStatus::aborted);
    EXPECT_NE(t->abort_reason.find(reason), std::string::npos) << t->abort_reason;
    // Every sample received before the fault is kept.
    EXPECT_GE(static_cast<std::size_t>(t->n_force), samples_before);
    EXPECT_GT(t->n_force, 0);
  }
  // The crosshead is not moving (asked through the emulator, which may be mute to rigd).
  void expect_stopped() {
    std::this_thread::sleep_for(100ms);
    auto a = emu_status();
    std::this_thread::sleep_for(300ms);
    auto b = emu_status();
    EXPECT_NEAR(a.value("travel_mm", 0.0), b.value("travel_mm", 1.0), 1e-6) << a.dump() << " / " << b.dump();
  }
  // After an abort in the soil that is no instrument fault: the cone goes back to the
  // contact point + the method's return height (3 mm) at its approach speed, then stops.
  void expect_retreated() {
    auto t = open_store()->trial(trial_id_);
    ASSERT_TRUE(t && t->contact_travel_mm);
    const double park_mm = *t->contact_travel_mm + quick_method().return_height_mm;
    json es;
    for (int i = 0; i < 200; ++i) {  // 13 mm at 120 mm/min = 6.5 s; 20 s at most
      es = emu_status();
      if (es.value("direction", "") == "stopped" && es.value("travel_mm", 0.0) > park_mm - 0.5) break;
      std::this_thread::sleep_for(100ms);
    }
    EXPECT_NEAR(es.value("travel_mm", 0.0), park_mm, 0.1) << es.dump();
    expect_stopped();
  }
  db::Id trial_id_ = 0;
};

TEST_F(FaultTest, OverloadFrame) {
  run_fault("penetration", [&] { emu("overload on"); }, "overload");
  expect_stopped();
}

TEST_F(FaultTest, SilentIndicator) {
  run_fault("penetration", [&] { emu("silence on"); }, "no frame from the indicator");
  expect_stopped();
}

TEST_F(FaultTest, IndicatorUnplugged) {
  run_fault("extraction", [&] { emu("unplug indicator"); }, "indicator");
  expect_stopped();
  // It comes back: the daemon reconnects by itself between trials.
  emu("replug indicator");
  wait_connected();
}

TEST_F(FaultTest, MuteStand) {
  // The stand stops answering (and ignores commands): the trial aborts on the timeout.
  run_fault("extraction", [&] { emu("stand-mute on"); }, "no answer from the stand");
}

TEST_F(FaultTest, StandUnplugged) {
  run_fault("penetration", [&] { emu("unplug stand"); }, "stand");
}

TEST_F(FaultTest, ForceLimit) {
  auto m = quick_method();
  m.name = "e2e-limit";
  m.force_limit_n = 20.0;  // 5 mm into 4 N/mm soil
  start_emulator(kSoil);
  start_daemon();
  wait_connected();
  const auto spec = add_specimen();
  add_method(m);
  json fin = start_and_follow(spec, "e2e-limit");
  EXPECT_EQ(fin.value("status", ""), "aborted");
  EXPECT_NE(fin.value("reason", "").find("beyond the limit"), std::string::npos) << fin.dump();
  trial_id_ = fin.value("trial_id", 0L);
  const auto raw = open_store()->load_raw(trial_id_);
  double deepest = 0;
  for (auto& p : raw.position) deepest = std::min(deepest, p.travel_mm);
  EXPECT_LT(deepest, -7.0);  // it did go in
  EXPECT_GT(deepest, -9.0);  // and stopped near 20 N (5 mm)
  expect_retreated();
}

// rigd's own load-cell limit ([safety] force_limit_n) applies over a method's: a method
// allowing 800 N still aborts at the 20 N the daemon is configured with, and the trial's
// stored settings say which limit it ran under.
TEST_F(FaultTest, SafetyForceLimitAppliesOverTheMethods) {
  auto m = quick_method();
  m.name = "e2e-lenient";
  m.force_limit_n = 800.0;
  start_emulator(kSoil);
  start_daemon("[safety]\nforce_limit_n = 20.0\n");
  wait_connected();
  const auto spec = add_specimen();
  add_method(m);
  json fin = start_and_follow(spec, "e2e-lenient");
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_NE(fin.value("reason", "").find("beyond the limit 20.0 N"), std::string::npos) << fin.dump();
  trial_id_ = fin.value("trial_id", 0L);
  const auto t = open_store()->trial(trial_id_);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(json::parse(t->instrument_settings_json)["safety"].value("force_limit_n", 0.0), 20.0);
  const auto raw = open_store()->load_raw(trial_id_);
  double peak = 0;
  for (auto& f : raw.force) peak = std::max(peak, f.force_n);
  EXPECT_LT(peak, 30.0) << "the method's 800 N was used";
}

TEST_F(FaultTest, RigAbortFromTheOperator) {
  run_fault("extraction", [&] {
    cli::ControlClient c(socket_path_);
    auto r = c.request({{"cmd", "abort"}, {"reason", "operator saw a crack"}});
    EXPECT_TRUE(r.value("ok", false)) << r.dump();
  }, "operator saw a crack");
  expect_retreated();
}

TEST_F(FaultTest, GarbageAndTruncatedFramesDoNotStopATrial) {
  start_emulator(std::string(kSoil) + "[faults]\ngarbage = 0.05\ntruncate = 0.05\n");
  start_daemon();
  wait_connected();
  const auto spec = add_specimen();
  add_method(quick_method());
  json fin = start_and_follow(spec, "e2e-quick");
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_NEAR(fin.value("adhesive_n", 0.0), 1.5, 0.5);
}

TEST_F(RigTest, SigtermStopsMotionClosesTheTrialAndExits) {
  start_emulator(kSoil);
  start_daemon();
  wait_connected();
  const auto spec = add_specimen();
  add_method(quick_method());
  cli::ControlClient c(socket_path_);
  c.request({{"cmd", "subscribe"}});
  auto r = c.request({{"cmd", "start"}, {"specimen_id", spec}, {"method", "e2e-quick"}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  for (int i = 0; i < 100; ++i) {
    auto ev = c.next(200);
    if (ev && ev->value("phase", "") == "penetration") break;
  }
  rigd_->signal(SIGTERM);
  auto code = rigd_->wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
  rigd_.reset();
  auto t = open_store()->trial(r.value("trial_id", 0L));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, db::TrialStatus::aborted);
  EXPECT_NE(t->abort_reason.find("SIGTERM"), std::string::npos) << t->abort_reason;
  EXPECT_GT(t->n_force, 0);
  auto a = emu_status();
  std::this_thread::sleep_for(300ms);
  EXPECT_NEAR(a.value("travel_mm", 0.0), emu_status().value("travel_mm", 1.0), 1e-6);
}

TEST_F(RigTest, SigkillMidTrialIsMarkedAbortedOnRestartAndTheStandIsStopped) {
  start_emulator(kSoil);
  start_daemon();
  wait_connected();
  const auto spec = add_specimen();
  add_method(quick_method());
  auto r = start(spec, "e2e-quick");
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  std::this_thread::sleep_for(2500ms);  // into penetration/extraction
  rigd_->signal(SIGKILL);
  rigd_->wait(5s);
  rigd_.reset();
  const auto committed = open_store()->trial(r.value("trial_id", 0L))->n_force;
  EXPECT_GT(committed, 0);
  start_daemon();
  wait_connected();
  auto t = open_store()->trial(r.value("trial_id", 0L));
  EXPECT_EQ(t->status, db::TrialStatus::aborted);
  EXPECT_EQ(t->abort_reason, "daemon restart");
  EXPECT_EQ(t->n_force, committed);  // nothing committed was lost
  auto a = emu_status();
  std::this_thread::sleep_for(300ms);
  EXPECT_NEAR(a.value("travel_mm", 0.0), emu_status().value("travel_mm", 1.0), 1e-6);  // told to stop
}
