// The rig executable against a real rigd and rig-emulate: Ctrl-C (or SIGHUP, a closed
// terminal) on `rig run` aborts the trial and stops the stand, `--detach` returns at once
// and leaves the trial to `rig watch`, the live line on a terminal shows the approach's
// travel and the peaks, a killed rigd is reported with how to stop the stand, and
// `rig status` fails (exit 1), without a stale reading, when the stand is gone.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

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

// `rig run --detach` returns as soon as rigd has started the trial (the quick trial takes
// ~17 s), naming it and `rig watch`; the trial goes on to its end.
TEST_F(RigCliTest, DetachedRunReturnsAtOnceAndWatchFollowsItToTheEnd) {
  const auto spec = add_specimen();
  add_method(quick_method());
  auto run = start_run(spec, {"--detach"});
  EXPECT_EQ(run->wait(3s), std::optional<int>(0)) << "rig run --detach did not return: " << log("run");
  auto printed = run->read_line(1s);
  ASSERT_TRUE(printed) << log("run");
  const long id = status()["trial"].value("id", 0L);
  ASSERT_NE(id, 0) << "no trial running after the detached start: " << log("run");
  EXPECT_EQ(*printed, "trial " + std::to_string(id) + " running: `rig watch " + std::to_string(id) +
                          "` follows it, `rig abort` stops it");
  EXPECT_NE(log("run").find("trial " + std::to_string(id) + " started"), std::string::npos) << log("run");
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

namespace {

// A pseudo-terminal for rig's stderr, so that rig shows its live line; read from the master.
class Terminal {
 public:
  Terminal() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) throw std::runtime_error("posix_openpt");
    path_ = ::ptsname(master_);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~Terminal() { ::close(master_); }
  const std::string& path() const { return path_; }
  // Reads what rig wrote until `child` exits (or `timeout`): the terminal must be drained.
  std::string read_until_exit(Child& child, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end && child.running()) drain(100);
    drain(100);
    return text_;
  }

 private:
  void drain(int wait_ms) {
    pollfd p{master_, POLLIN, 0};
    ::poll(&p, 1, wait_ms);
    char buf[4096];
    for (ssize_t n; (n = ::read(master_, buf, sizeof buf)) > 0;) text_.append(buf, static_cast<std::size_t>(n));
  }
  int master_ = -1;
  std::string path_, text_;
};

// The live lines of phase `phase` in a terminal's text (each begins after a \r).
std::vector<std::string> live_lines(const std::string& text, const std::string& phase) {
  std::vector<std::string> out;
  for (std::size_t at = text.find('\r'); at != std::string::npos; at = text.find('\r', at + 1)) {
    const auto end = text.find_first_of("\r\n\x1b", at + 1);
    const std::string line = text.substr(at + 1, end == std::string::npos ? std::string::npos : end - at - 1);
    if (line.rfind(phase + " ", 0) == 0) out.push_back(line);
  }
  return out;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& what) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
}

}  // namespace

// On a terminal the live line shows, in the approach, the travel so far (the fast part's
// remainder, then the approach's bound, and from the second replicate on the distance to
// the surface expected at the last contact) instead of "depth 0.00", and from the
// penetration on the peak so far, with the adhesive peak in the extraction.
TEST_F(RigCliTest, LiveLineShowsTheApproachsTravelAndTheRunningPeaks) {
  const auto spec = add_specimen();
  auto m = quick_method();  // the soil's surface is 3 mm below the start
  m.name = "e2e-live";
  m.fast_approach_mm = 2.0;
  m.fast_approach_speed_mm_min = 300.0;
  m.approach_speed_mm_min = 60.0;
  m.penetration_depth_mm = 3.0;
  m.extraction_speed_mm_min = 120.0;
  add_method(m);
  Terminal term;
  auto run = std::make_unique<Child>(std::vector<std::string>{RIG_BIN, "--socket", socket_path_, "run", "--specimen",
                                                              std::to_string(spec), "--method", "e2e-live",
                                                              "--replicates", "2", "--yes"},
                                     term.path());
  const std::string text = term.read_until_exit(*run, 90s);
  ASSERT_EQ(run->wait(1s), std::optional<int>(0)) << text;
  const auto approach = live_lines(text, "approach");
  ASSERT_FALSE(approach.empty()) << text;
  EXPECT_FALSE(any_contains(approach, "depth")) << text;
  EXPECT_TRUE(any_contains(approach, " mm down (fast, ")) << text;
  EXPECT_TRUE(any_contains(approach, " mm down of at most 60 mm")) << text;
  // The second replicate starts 3 mm (the return height) above the first one's contact.
  EXPECT_TRUE(any_contains(approach, "surface expected in ")) << text;
  const auto penetration = live_lines(text, "penetration");
  ASSERT_FALSE(penetration.empty()) << text;
  EXPECT_TRUE(any_contains(penetration, "  peak ")) << text;
  const auto extraction = live_lines(text, "extraction");
  ASSERT_FALSE(extraction.empty()) << text;
  EXPECT_TRUE(any_contains(extraction, "  adhesive peak ")) << text;
  // The peak shown at the end of the extraction is the stored compressive peak (3 decimals).
  char stored[64];
  std::snprintf(stored, sizeof stored, "  peak %.3f N", open_store()->compute_results(2).compressive_n);
  EXPECT_NE(extraction.back().find(stored), std::string::npos) << extraction.back() << " / " << stored;
}

// kill -9 of rigd under a following `rig run`: rig says the stand may still be moving and
// how to stop it, not only that the connection closed.
TEST_F(RigCliTest, RunTellsHowToStopTheStandWhenRigdDies) {
  const auto spec = add_specimen();
  add_method(quick_method());
  cli::ControlClient events(socket_path_);
  events.request({{"cmd", "subscribe"}});
  auto run = start_run(spec);
  const long id = wait_for_phase(events, "penetration");
  rigd_->signal(SIGKILL);
  EXPECT_EQ(run->wait(5s), std::optional<int>(1)) << log("run");
  const std::string err = log("run");
  EXPECT_NE(err.find("rig: error: rigd closed the connection during trial " + std::to_string(id) +
                     ": the stand may still be moving. Press its STOP key now"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("`rig stand stop`"), std::string::npos) << err;
  rigd_->wait(5s);
  rigd_.reset();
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
