// Moving the cone outside a trial over real pseudo-terminals (rig-emulate <-> rigd): the
// retreat above the contact point after an abort, the start refused below the last contact
// until `rig stand return`, a jog, and stand commands refused during a trial.
#include <cmath>
#include <thread>

#include "rig/test/rig_fixture.hpp"

using namespace rig;
using namespace rig::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
const char* const kSoil = kQuietLinearSoil;

// Events of one subscription until `stop` says so (or the timeout); returns the last one.
json follow(cli::ControlClient& c, const std::function<bool(const json&)>& stop, std::chrono::seconds timeout = 90s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    auto ev = c.next(500);
    if (ev && stop(*ev)) return *ev;
    if (c.closed()) break;
  }
  ADD_FAILURE() << "event not seen in time";
  return {};
}

bool is_stand_end(const json& ev) { return ev.value("event", "") == "stand" && ev.value("done", false); }
}  // namespace

class StandE2E : public RigTest {
 protected:
  void bring_up() {
    start_emulator(kSoil);
    start_daemon("[indicator]\nbaud = 115200\n");
    wait_connected();
    spec_ = add_specimen();
    add_method(quick_method());
  }
  json stand(const json& req) {
    cli::ControlClient c(socket_path_);
    json r = req;
    r["cmd"] = "stand";
    return c.request(r);
  }
  // A jog or a return, followed to its end (the "stand" event of its motion id).
  json stand_and_wait(const json& req) {
    cli::ControlClient c(socket_path_);
    c.request({{"cmd", "subscribe"}});
    json r = req;
    r["cmd"] = "stand";
    json reply = c.request(r);
    EXPECT_TRUE(reply.value("ok", false)) << reply.dump();
    if (!reply.value("ok", false) || reply.value("done", false)) return reply;
    const long id = reply.value("motion_id", 0L);
    return follow(c, [id](const json& ev) { return is_stand_end(ev) && ev.value("motion_id", 0L) == id; }, 60s);
  }
  double emu_travel() { return emu_status().value("travel_mm", 0.0); }
  db::Id spec_ = 0;
};

TEST_F(StandE2E, AbortDuringPenetrationRetreatsAboveTheContactPoint) {
  bring_up();
  cli::ControlClient c(socket_path_);
  c.request({{"cmd", "subscribe"}});
  json r = c.request({{"cmd", "start"}, {"specimen_id", spec_}, {"method", "e2e-quick"}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  const long id = r.value("trial_id", 0L);
  follow(c, [](const json& ev) { return ev.value("event", "") == "phase" && ev.value("phase", "") == "penetration"; });
  std::this_thread::sleep_for(500ms);  // ~4 mm into the soil at 500 mm/min
  {
    cli::ControlClient a(socket_path_);
    EXPECT_TRUE(a.request({{"cmd", "abort"}, {"reason", "test abort"}}).value("aborted", false));
  }
  json fin = follow(c, [id](const json& ev) { return ev.value("event", "") == "finished" && ev.value("trial_id", 0L) == id; });
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  const double abort_travel = emu_travel();
  json end = follow(c, [id](const json& ev) { return is_stand_end(ev) && ev.value("trial_id", 0L) == id; }, 60s);
  EXPECT_EQ(end.value("end", ""), "reached") << end.dump();

  auto trial = open_store()->trial(id);
  ASSERT_TRUE(trial && trial->contact_travel_mm);
  EXPECT_EQ(trial->status, db::TrialStatus::aborted);
  EXPECT_EQ(trial->abort_reason, "test abort");
  EXPECT_GT(trial->n_force, 0);
  const double contact = *trial->contact_travel_mm;
  EXPECT_LT(abort_travel, contact - 2.0) << "the abort came before the cone was in the soil";
  std::this_thread::sleep_for(300ms);
  auto es = emu_status();
  // Above the contact by the method's return height (3 mm), stopped within a poll.
  EXPECT_NEAR(es.value("travel_mm", 0.0), contact + quick_method().return_height_mm, 0.1) << es.dump();
  EXPECT_EQ(es.value("direction", ""), "stopped") << es.dump();
  EXPECT_NEAR(es.value("force_n", 1.0), 0.0, 0.2) << es.dump();
  std::printf("abort at %.2f mm (contact %.2f mm): retreat ended at %.2f mm\n", abort_travel, contact,
              es.value("travel_mm", 0.0));
}

TEST_F(StandE2E, StartBelowTheLastContactIsRefusedUntilStandReturn) {
  bring_up();
  json fin = start_and_follow(spec_, "e2e-quick");
  ASSERT_EQ(fin.value("status", ""), "completed") << fin.dump();
  const double contact = *open_store()->trial(fin.value("trial_id", 0L))->contact_travel_mm;
  // The cone 2 mm below the contact (8 N in this soil, under the 19.62 N a downward move allows).
  json down = stand_and_wait({{"action", "jog"}, {"mm", -(quick_method().return_height_mm + 2.0)}, {"speed_mm_min", 120.0}});
  ASSERT_EQ(down.value("end", ""), "reached") << down.dump();
  ASSERT_LT(emu_travel(), contact - 1.5);

  json refused = start(spec_, "e2e-quick");
  EXPECT_FALSE(refused.value("ok", true)) << refused.dump();
  const std::string err = refused.value("error", "");
  EXPECT_NE(err.find("below the last trial's contact point"), std::string::npos) << err;
  EXPECT_NE(err.find("rig stand return"), std::string::npos) << err;

  json back = stand_and_wait({{"action", "return"}, {"speed_mm_min", 120.0}});
  EXPECT_EQ(back.value("end", ""), "reached") << back.dump();
  EXPECT_GE(emu_travel(), contact + quick_method().return_height_mm - 0.05);
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  fin = start_and_follow(spec_, "e2e-quick");
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
}

TEST_F(StandE2E, JogMovesTheAskedDistanceAndStandCommandsAreRefusedDuringATrial) {
  bring_up();
  const double before = emu_travel();
  json end = stand_and_wait({{"action", "jog"}, {"mm", 2.0}});  // the default 20 mm/min
  EXPECT_EQ(end.value("end", ""), "reached") << end.dump();
  std::this_thread::sleep_for(200ms);
  EXPECT_NEAR(emu_travel() - before, 2.0, 0.1);
  EXPECT_NEAR(end.value("moved_mm", 0.0), 2.0, 0.1) << end.dump();
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");

  json up_refused, jog_refused, stop_reply;
  json fin = start_and_follow(spec_, "e2e-quick", [&](const json& ev) {
    if (ev.value("event", "") != "phase" || ev.value("phase", "") != "approach") return;
    up_refused = stand({{"action", "up"}});
    jog_refused = stand({{"action", "jog"}, {"mm", 1.0}});
    stop_reply = stand({{"action", "stop"}});  // aborts the trial, as rig abort
  });
  EXPECT_FALSE(up_refused.value("ok", true)) << up_refused.dump();
  EXPECT_NE(up_refused.value("error", "").find("is running"), std::string::npos) << up_refused.dump();
  EXPECT_FALSE(jog_refused.value("ok", true)) << jog_refused.dump();
  EXPECT_TRUE(stop_reply.value("aborted", false)) << stop_reply.dump();
  EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
  EXPECT_EQ(fin.value("reason", ""), "rig stand stop") << fin.dump();
}
