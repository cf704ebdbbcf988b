// rigd's objects without its sockets: the trial session, the motion session, the
// instruments and the storage on an io_context of the test's own, wired as Daemon::Daemon
// wires them (tools/rigd/daemon.cpp), against the real rig-emulate over pseudo-terminals
// (the rig fixture of tests/support, without rigd) or a pty the test plays the stand on
// (tests/daq/pty_pair.hpp). The events go to a recorder instead of the control socket and
// the browser.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "control_front_end.hpp"
#include "events.hpp"
#include "instruments.hpp"
#include "motion_session.hpp"
#include "pty_pair.hpp"
#include "rig/common/time.hpp"
#include "rig/test/rig_fixture.hpp"
#include "session_wiring.hpp"
#include "storage.hpp"
#include "ticker.hpp"
#include "trial_session.hpp"
#include "web_front_end.hpp"

using namespace rig;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// The sessions' events, as a control-socket subscriber would see them.
class Recorder final : public rigd::EventListener {
 public:
  void event(const std::string& line) override { events.push_back(json::parse(line)); }
  bool wants_live() const override { return true; }
  void trial_point(const rigd::TrialPoint&) override { ++points; }
  // The first event matching, if any.
  const json* find(const std::function<bool(const json&)>& pred) const {
    for (const auto& e : events)
      if (pred(e)) return &e;
    return nullptr;
  }
  std::vector<json> events;
  std::size_t points = 0;
};

bool is(const json& e, const std::string& event, const std::string& key = "", const std::string& value = "") {
  return e.value("event", "") == event && (key.empty() || e.value(key, "") == value);
}

// The daemon's objects on the test's io_context, wired by the daemon's own wire_sessions.
struct Rig {
  explicit Rig(const control::Config& c)
      : cfg(c),
        ticker(io, rigd::sessions_active(trials, motion), rigd::sessions_tick(trials, motion)),
        instruments(io, cfg),
        storage(io, cfg),
        trials(cfg, instruments, storage, motion, events, ticker),
        motion(cfg, instruments, storage, trials, events, ticker) {
    rigd::wire_sessions(instruments, storage, trials, motion, ticker);
    events.add(recorder);
  }
  // Start-up as the daemon's, without the sockets.
  void start_up() {
    instruments.open_stand_first();
    storage.open_database();
    trials.load_last_contact();
    storage.start_writer();
    instruments.start();
  }
  template <class Pred>
  bool run_until(Pred pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!pred() && std::chrono::steady_clock::now() < end) {
      io.run_for(5ms);
      if (io.stopped()) io.restart();
    }
    return pred();
  }
  void run_for(std::chrono::milliseconds d) {
    run_until([] { return false; }, d);
  }

  control::Config cfg;
  boost::asio::io_context io;
  Recorder recorder;
  rigd::Events events;
  rigd::Ticker ticker;
  rigd::Instruments instruments;
  rigd::Storage storage;
  rigd::TrialSession trials;
  rigd::MotionSession motion;
};

const db::Caller kAnna{1000, "anna"};

control::StandRequest stand(control::StandRequest::Action a, double jog_mm = 0.0) {
  control::StandRequest r;
  r.action = a;
  r.jog_mm = jog_mm;
  return r;
}

}  // namespace

// rig-emulate (kQuietLinearSoil: the surface 3 mm below the start) and the objects on its links.
class RigdSessions : public test::RigTest {
 protected:
  void bring_up() {
    start_emulator(test::kQuietLinearSoil);
    control::Config c;
    c.source = "sessions_test";
    c.database = db_path_;
    c.recovery_dir = recovery_dir_;
    c.indicator.port = (dir_ / "dev/indicator").string();
    c.indicator.baud = 115200;
    c.stand.port = (dir_ / "dev/stand").string();
    // As the e2e fixture's rigd: faster reconnects, instrument timeouts for a loaded host.
    c.reconnect_interval_ms = 200;
    c.safety.indicator_timeout_ms = 1500;
    c.safety.stand_timeout_ms = 1500;
    rig_ = std::make_unique<Rig>(c);
    rig_->start_up();
    ASSERT_TRUE(rig_->run_until([&] {
      return rig_->instruments.frame_rate_hz() > 0.0 && rig_->instruments.stand_answering(common::monotonic_ns_now());
    }, 15s)) << "instruments not answering";
    spec_ = add_specimen();
    add_method(test::quick_method());
  }
  // Starts the quick method; the trial id.
  db::Id start_trial() {
    control::StartRequest r;
    r.specimen_id = spec_;
    r.method = "e2e-quick";
    r.operator_name = "anna";
    const json reply = json::parse(rig_->trials.start(r, kAnna));
    EXPECT_TRUE(reply.value("ok", false)) << reply.dump();
    return reply.value("trial_id", db::Id{0});
  }
  bool wait_for(const std::function<bool(const json&)>& pred, std::chrono::milliseconds timeout = 60s) {
    return rig_->run_until([&] { return rig_->recorder.find(pred) != nullptr; }, timeout);
  }
  json event(const std::function<bool(const json&)>& pred) {
    const json* e = rig_->recorder.find(pred);
    return e ? *e : json();
  }
  std::unique_ptr<Rig> rig_;
  db::Id spec_ = 0;
};

TEST_F(RigdSessions, MotionRefusesAJogDuringATrialAndItsStopAbortsTheTrial) {
  bring_up();
  const db::Id id = start_trial();
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "phase", "phase", "approach"); }));
  ASSERT_TRUE(rig_->trials.running());

  const json jog = json::parse(rig_->motion.request(stand(control::StandRequest::Action::jog, 1.0), kAnna));
  EXPECT_EQ(jog, json({{"ok", false},
                       {"error", "trial " + std::to_string(id) + " is running: use `rig abort` (or `rig stand stop`)"}}));
  const json up = json::parse(rig_->motion.request(stand(control::StandRequest::Action::up), kAnna));
  EXPECT_FALSE(up.value("ok", true)) << up.dump();
  EXPECT_FALSE(rig_->motion.moving());

  const json stop = json::parse(rig_->motion.request(stand(control::StandRequest::Action::stop), kAnna));
  EXPECT_EQ(stop, json({{"ok", true}, {"trial_id", id}, {"aborted", true}}));
  ASSERT_TRUE(wait_for([id](const json& e) { return is(e, "finished") && e.value("trial_id", db::Id{0}) == id; }));
  const json fin = event([](const json& e) { return is(e, "finished"); });
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_EQ(fin.value("reason", ""), "rig stand stop") << fin.dump();
  EXPECT_FALSE(rig_->trials.running());
  // No contact yet: no retreat; the stand stopped, the idle watch on it.
  EXPECT_FALSE(rig_->motion.moving());
  rig_->run_for(300ms);
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  EXPECT_EQ(rig_->recorder.find([](const json& e) { return is(e, "stand"); }), nullptr);
  // Stored with the client who stopped it, every sample the session saw.
  auto trial = open_store()->trial(id);
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->abort_reason, "rig stand stop");
  EXPECT_EQ(trial->n_force, fin.value("force_samples", -1)) << fin.dump();
  EXPECT_EQ(trial->n_position, fin.value("position_samples", -1)) << fin.dump();
}

TEST_F(RigdSessions, MotionAcceptsAStopWhileIdleAndDuringAJog) {
  bring_up();
  const json idle = json::parse(rig_->motion.request(stand(control::StandRequest::Action::stop), kAnna));
  EXPECT_EQ(idle, json({{"ok", true}, {"aborted", false}, {"stopped", true}}));
  EXPECT_TRUE(rig_->motion.idle_watch().armed());  // watched to rest

  const json jog = json::parse(rig_->motion.request(stand(control::StandRequest::Action::jog, 2.0), kAnna));
  ASSERT_TRUE(jog.value("ok", false)) << jog.dump();
  const auto motion_id = jog.value("motion_id", 0);
  EXPECT_EQ(jog.value("what", ""), "jog +2.00 mm");
  EXPECT_TRUE(rig_->motion.moving());
  // A second move is refused while one runs; a start too.
  const json again = json::parse(rig_->motion.request(stand(control::StandRequest::Action::down), kAnna));
  EXPECT_NE(again.value("error", "").find("already moving (jog +2.00 mm)"), std::string::npos) << again.dump();
  rig_->run_for(300ms);
  control::StartRequest sr;
  sr.specimen_id = spec_;
  sr.method = "e2e-quick";
  const json start = json::parse(rig_->trials.start(sr, kAnna));
  EXPECT_NE(start.value("error", "").find("the stand is moving (jog +2.00 mm)"), std::string::npos) << start.dump();

  const json stop = json::parse(rig_->motion.request(stand(control::StandRequest::Action::stop), kAnna));
  EXPECT_EQ(stop, json({{"ok", true}, {"stopped", true}, {"motion_id", motion_id}}));
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "stand"); }, 10s));
  const json end = event([](const json& e) { return is(e, "stand"); });
  EXPECT_EQ(end.value("end", ""), "stopped") << end.dump();
  EXPECT_EQ(end.value("motion_id", 0), motion_id) << end.dump();
  EXPECT_GT(end.value("moved_mm", 0.0), 0.0) << end.dump();
  EXPECT_LT(end.value("moved_mm", 9.0), 2.0) << end.dump();
  EXPECT_FALSE(rig_->motion.moving());
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  // An abort's reason is never a cause for refusal: its control characters are escaped.
  const json abort = json::parse(rig_->motion.abort({"bad\x1b[2Jreason"}, kAnna));
  EXPECT_EQ(abort, json({{"ok", true}, {"aborted", false}, {"stopped", true}}));
}

TEST_F(RigdSessions, TrialRetreatsAboveTheContactPointAfterAnAbortInThePenetration) {
  bring_up();
  const db::Id id = start_trial();
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "phase", "phase", "penetration"); }));
  rig_->run_for(500ms);  // ~4 mm into the soil at 500 mm/min
  const json abort = json::parse(rig_->motion.abort({"test abort"}, kAnna));
  EXPECT_EQ(abort, json({{"ok", true}, {"trial_id", id}, {"aborted", true}}));
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "finished"); }));
  const double abort_travel = emu_status().value("travel_mm", 0.0);
  EXPECT_TRUE(rig_->motion.moving());
  EXPECT_NE(rig_->motion.moving_what().value_or("").find("retreat after trial " + std::to_string(id)), std::string::npos);
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "stand"); }, 60s));
  const json end = event([](const json& e) { return is(e, "stand"); });
  EXPECT_EQ(end.value("end", ""), "reached") << end.dump();
  EXPECT_EQ(end.value("trial_id", db::Id{0}), id) << end.dump();

  auto trial = open_store()->trial(id);
  ASSERT_TRUE(trial && trial->contact_travel_mm);
  EXPECT_EQ(trial->abort_reason, "test abort");
  const double contact = *trial->contact_travel_mm;
  EXPECT_LT(abort_travel, contact - 2.0) << "the abort came before the cone was in the soil";
  ASSERT_TRUE(rig_->trials.last_contact());
  EXPECT_EQ(rig_->trials.last_contact()->trial_id, id);
  EXPECT_DOUBLE_EQ(rig_->trials.last_contact()->travel_mm, contact);
  rig_->run_for(300ms);
  const json es = emu_status();
  EXPECT_NEAR(es.value("travel_mm", 0.0), contact + test::quick_method().return_height_mm, 0.1) << es.dump();
  EXPECT_EQ(es.value("direction", ""), "stopped") << es.dump();
  EXPECT_GT(rig_->recorder.points, 0u);
  // Every sample the session received is stored.
  const json fin = event([](const json& e) { return is(e, "finished"); });
  EXPECT_EQ(trial->n_force, fin.value("force_samples", -1)) << fin.dump();
}

TEST_F(RigdSessions, NoRetreatAfterAnInstrumentFault) {
  bring_up();
  const db::Id id = start_trial();
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "phase", "phase", "penetration"); }));
  rig_->run_for(200ms);
  rig_->trials.on_fault("indicator: test fault");  // as the instruments report one
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "finished"); }));
  EXPECT_EQ(event([](const json& e) { return is(e, "finished"); }).value("reason", ""), "indicator: test fault");
  EXPECT_FALSE(rig_->motion.moving());
  rig_->run_for(500ms);
  EXPECT_EQ(rig_->recorder.find([](const json& e) { return is(e, "stand"); }), nullptr);
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  auto trial = open_store()->trial(id);
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->status, db::TrialStatus::aborted);
}

// The front ends only translate: a request to either is a call on the sessions, and its
// reply is theirs (no socket: the control server does not listen, the web server is off).
TEST_F(RigdSessions, FrontEndsTranslateRequestsIntoCallsOnTheSessions) {
  bring_up();
  rigd::ControlFrontEnd control(rig_->io, rig_->cfg, rig_->instruments, rig_->storage, rig_->trials, rig_->motion);
  rigd::WebFrontEnd web(rig_->io, rig_->cfg, rig_->instruments, rig_->storage, rig_->trials, rig_->motion);
  const rigd::WebApi api = web.api();
  const int uid = static_cast<int>(::getuid());

  const json status = json::parse(control.handle(control::StatusRequest{}, uid));
  EXPECT_EQ(status.value("state", ""), "idle") << status.dump();
  EXPECT_TRUE(status["indicator"].value("answering", false)) << status.dump();
  EXPECT_TRUE(status["stand"].value("answering", false)) << status.dump();
  EXPECT_TRUE(status["storage"].value("ok", false)) << status.dump();
  const json web_status = json::parse(api.status());
  EXPECT_EQ(web_status.value("state", ""), "idle") << web_status.dump();
  EXPECT_EQ(web_status["storage"], status["storage"]);
  EXPECT_EQ(json::parse(control.handle(control::SubscribeRequest{}, uid)), json({{"ok", true}, {"subscribed", true}}));
  EXPECT_EQ(json::parse(control.handle(control::InjectRequest{}, uid)),
            json({{"ok", false}, {"error", "fault injection is off (start rigd with RIGD_FAULT_INJECTION=1)"}}));
  EXPECT_EQ(json::parse(api.abort("from the page", "anna (web)")), json({{"ok", true}, {"aborted", false}, {"stopped", true}}));

  control::StartRequest start;
  start.specimen_id = spec_;
  start.method = "e2e-quick";
  start.operator_name = "kim";
  const json started = json::parse(control.handle(start, uid));
  ASSERT_TRUE(started.value("ok", false)) << started.dump();
  const db::Id id = started.value("trial_id", db::Id{0});
  const json refused = json::parse(api.start(spec_, "e2e-quick", "kim", "anna (web)"));
  EXPECT_EQ(refused, json({{"ok", false}, {"error", "trial " + std::to_string(id) + " is running"}}));
  EXPECT_EQ(json::parse(control.handle(control::StatusRequest{}, uid)).value("state", ""), "running");
  control::StandRequest stop;
  stop.action = control::StandRequest::Action::stop;
  EXPECT_EQ(json::parse(control.handle(stop, uid)), json({{"ok", true}, {"trial_id", id}, {"aborted", true}}));
  ASSERT_TRUE(wait_for([](const json& e) { return is(e, "finished"); }));
  const json after = json::parse(control.handle(control::StatusRequest{}, uid));
  EXPECT_EQ(after["last_trial"].value("status", ""), "aborted") << after.dump();
  const auto doc = api.trial(id);
  ASSERT_TRUE(doc);
  EXPECT_EQ(json::parse(*doc)["trial"].value("abort_reason", ""), "rig stand stop");
}

// The stop is on the wire when the request returns, the loop not run: the test plays the
// stand on a pty and reads what the driver wrote. No indicator: a stop needs only the stand.
TEST(RigdMotionSession, StopIsWrittenBeforeTheRequestReturnsAndRefusedOnlyWithoutAStand) {
  rig::test::TempDir dir("rigd-sessions");
  rig::daq::test::PtyPair pty;
  control::Config c;
  c.database = (dir / "soilrig.db").string();
  c.recovery_dir = (dir / "recovery").string();
  c.indicator.port = (dir / "no-indicator").string();
  c.stand.port = pty.slave_path();
  Rig rig(c);
  rig.storage.open_database();
  rig.storage.start_writer();

  // Not connected: the one refusal.
  const json refused = json::parse(rig.motion.request(stand(control::StandRequest::Action::stop), kAnna));
  EXPECT_EQ(refused, json({{"ok", false}, {"error", "no trial is running and the stand is not connected: stop not sent"}}));

  rig.instruments.open_stand_first();
  ASSERT_TRUE(rig.instruments.stand().is_open());
  EXPECT_NE(pty.read_available(500ms).find('s'), std::string::npos);  // told to stop on connect
  rig.run_for(50ms);
  pty.read_available(20ms);  // the travel query
  const json stop = json::parse(rig.motion.request(stand(control::StandRequest::Action::stop), kAnna));
  EXPECT_EQ(stop, json({{"ok", true}, {"aborted", false}, {"stopped", true}}));
  EXPECT_EQ(pty.read_available(), "s");
  const json abort = json::parse(rig.motion.abort({"operator"}, kAnna));
  EXPECT_EQ(abort, json({{"ok", true}, {"aborted", false}, {"stopped", true}}));
  EXPECT_EQ(pty.read_available(), "s");
  // A jog needs the indicator (the force is watched while the stand moves).
  const json jog = json::parse(rig.motion.request(stand(control::StandRequest::Action::jog, 1.0), kAnna));
  EXPECT_FALSE(jog.value("ok", true)) << jog.dump();
}
