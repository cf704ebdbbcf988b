// The rig executable against a real rigd and rig-emulate: Ctrl-C (or SIGHUP, a closed
// terminal) on `rig run` aborts the trial and stops the stand, `--detach` leaves it
// running for `rig watch`, and `rig status` fails (exit 1), without a stale reading, when
// the stand is gone.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "rig/test/files.hpp"
#include "rig/test/rig_fixture.hpp"

using namespace rig;
using namespace rig::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
const char* const kSoil = kQuietLinearSoil;
}  // namespace

class RigCliTest : public RigTest {
 protected:
  void SetUp() override {
    RigTest::SetUp();
    start_emulator(kSoil);
    start_daemon("[indicator]\nbaud = 115200\n");
    wait_connected();
  }
  // `rig --socket <rigd's> ARGS...`, its stderr in <name>.log.
  std::unique_ptr<Child> rig(const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), {RIG_BIN, "--socket", socket_path_});
    return std::make_unique<Child>(std::move(args), (dir_ / (name + ".log")).string());
  }
  std::string log(const std::string& name) { return read_file(dir_ / (name + ".log")); }
  // Blocks until the running trial reaches `phase` (from rigd's own events).
  long wait_for_phase(cli::ControlClient& events, const std::string& phase, std::chrono::seconds timeout = 30s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto ev = events.next(200);
      if (ev && ev->value("event", "") == "phase" && ev->value("phase", "") == phase) return ev->value("trial_id", 0L);
    }
    ADD_FAILURE() << "no trial reached " << phase;
    return 0;
  }
  void interrupt_run_in_penetration(int sig, const std::string& reason);
  std::unique_ptr<Child> start_run(db::Id spec, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"run", "--specimen", std::to_string(spec), "--method", "e2e-quick", "--yes"};
    args.insert(args.end(), extra.begin(), extra.end());
    return rig("run", args);
  }
};

// rig run gets `sig` well into the penetration: exit 1, the trial stored aborted with
// `reason`, the crosshead stopped short of the full depth and then back above the contact.
void RigCliTest::interrupt_run_in_penetration(int sig, const std::string& reason) {
  const auto spec = add_specimen();
  add_method(quick_method());
  cli::ControlClient events(socket_path_);
  events.request({{"cmd", "subscribe"}});
  auto run = start_run(spec);
  const long id = wait_for_phase(events, "penetration");
  std::this_thread::sleep_for(300ms);  // well into the penetration
  run->signal(sig);
  EXPECT_EQ(run->wait(10s), std::optional<int>(1)) << log("run");
  auto out = run->read_line(1s);
  ASSERT_TRUE(out) << log("run");
  EXPECT_EQ(out->rfind("trial " + std::to_string(id) + " aborted: ", 0), 0u) << *out;
  // No extraction happened: its peak is "–", not 0 N.
  EXPECT_NE(out->find(", adhesive – ("), std::string::npos) << *out;
  EXPECT_NE(log("run").find("rig: error: trial " + std::to_string(id) + " aborted: " + reason), std::string::npos)
      << log("run");
  auto t = open_store()->trial(id);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, db::TrialStatus::aborted);
  EXPECT_EQ(t->abort_reason, reason);
  // The crosshead stopped in the soil, short of the quick method's 10 mm (the stored
  // travel never went deeper), then rigd's retreat after an abort took the cone back to
  // the contact plus the method's return height, where it rests.
  const auto raw = open_store()->load_raw(id);
  double deepest = 0;
  for (const auto& p : raw.position) deepest = std::min(deepest, p.travel_mm);
  ASSERT_TRUE(t->contact_travel_mm);
  EXPECT_GT(deepest, *t->contact_travel_mm - quick_method().penetration_depth_mm + 0.5)
      << "went on to the full depth";
  json a, b;
  for (auto end = std::chrono::steady_clock::now() + 20s; std::chrono::steady_clock::now() < end;) {
    a = emu_status();
    std::this_thread::sleep_for(300ms);
    b = emu_status();
    if (b.value("direction", "") == "stopped" &&
        std::abs(a.value("travel_mm", 0.0) - b.value("travel_mm", 1.0)) < 1e-6)
      break;
  }
  EXPECT_EQ(b.value("direction", ""), "stopped") << b.dump();
  EXPECT_NEAR(a.value("travel_mm", 0.0), b.value("travel_mm", 1.0), 1e-6) << a.dump() << " / " << b.dump();
  EXPECT_NEAR(b.value("travel_mm", 0.0), *t->contact_travel_mm + quick_method().return_height_mm, 0.15) << b.dump();
}

TEST_F(RigCliTest, CtrlCOnRunAbortsTheTrialAndStopsTheStand) {
  interrupt_run_in_penetration(SIGINT, "interrupted by Ctrl-C (rig run)");
}

TEST_F(RigCliTest, ClosingTheTerminalOfRunAbortsTheTrial) {
  interrupt_run_in_penetration(SIGHUP, "interrupted by SIGHUP (terminal closed) (rig run)");
}

TEST_F(RigCliTest, DetachedRunGoesOnAndWatchFollowsItToTheEnd) {
  const auto spec = add_specimen();
  add_method(quick_method());
  cli::ControlClient events(socket_path_);
  events.request({{"cmd", "subscribe"}});
  auto run = start_run(spec, {"--detach"});
  const long id = wait_for_phase(events, "penetration");
  run->signal(SIGINT);
  EXPECT_EQ(run->wait(5s), std::optional<int>(0)) << log("run");
  EXPECT_NE(log("run").find("rig watch " + std::to_string(id)), std::string::npos) << log("run");
  EXPECT_EQ(status().value("state", ""), "running");

  auto watch = rig("watch", {"watch"});
  auto out = watch->read_line(60s);
  ASSERT_TRUE(out) << log("watch");
  EXPECT_EQ(out->rfind("trial " + std::to_string(id) + " completed: compressive ", 0), 0u) << *out;
  EXPECT_EQ(watch->wait(5s), std::optional<int>(0)) << log("watch");
  EXPECT_NE(log("watch").find("[extraction]"), std::string::npos) << log("watch");  // it showed the phases
  EXPECT_EQ(open_store()->trial(id)->status, db::TrialStatus::completed);

  // Nothing left to watch: says so, with the last trial, and fails.
  auto again = rig("again", {"watch"});
  EXPECT_EQ(again->wait(5s), std::optional<int>(1));
  EXPECT_NE(log("again").find("no trial is running; last trial: trial " + std::to_string(id) + " completed"),
            std::string::npos)
      << log("again");
  auto by_id = rig("by_id", {"watch", std::to_string(id)});
  EXPECT_EQ(by_id->wait(5s), std::optional<int>(1));
  EXPECT_NE(log("by_id").find("trial " + std::to_string(id) + " is not running; last trial: trial " +
                              std::to_string(id) + " completed"),
            std::string::npos)
      << log("by_id");
}

TEST_F(RigCliTest, StatusFailsWithoutAStaleReadingWhenTheStandIsGone) {
  auto ok = rig("ok", {"status"});
  EXPECT_EQ(ok->wait(5s), std::optional<int>(0)) << log("ok");
  ASSERT_EQ(emu("unplug stand"), "ok");
  for (int i = 0; i < 50 && status()["stand"].value("connected", true); ++i) std::this_thread::sleep_for(100ms);
  auto s = status();
  EXPECT_FALSE(s["stand"].value("connected", true)) << s.dump();
  EXPECT_FALSE(s["stand"].contains("travel_mm")) << s.dump();
  EXPECT_TRUE(s["stand"]["last_seen_s"].is_number()) << s.dump();

  auto text = rig("text", {"status"});
  EXPECT_EQ(text->wait(5s), std::optional<int>(1)) << log("text");
  std::string lines;
  while (auto l = text->read_line(500ms)) lines += *l + "\n";
  EXPECT_NE(lines.find("stand      NOT connected"), std::string::npos) << lines;
  EXPECT_NE(lines.find("s ago"), std::string::npos) << lines;
  EXPECT_EQ(lines.find("travel"), std::string::npos) << lines;
  EXPECT_NE(log("text").find("rig: error: stand not connected"), std::string::npos) << log("text");
  auto js = rig("json", {"status", "--json"});
  EXPECT_EQ(js->wait(5s), std::optional<int>(1)) << log("json");
}
