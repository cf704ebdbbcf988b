// Serial faults at random: RIG_CHAOS_TRIALS trials (default 12), each with
// one fault of a random kind injected at a random moment, then cleared. Whatever the
// fault: rigd stays up; a benign one (garbage, truncation, dropped frames, a burst)
// lets the trial complete; a dangerous one (overload, silent indicator, either port
// gone, a mute stand) aborts it with a reason naming the cause; every sample rigd
// reported is in the database (nothing dropped silently); the trial is never resumed;
// once the fault is cleared the crosshead is stopped and the next trial can start.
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
struct Fault {
  const char* kind;
  const char* inject;
  const char* clear;
  const char* reason;  // expected in the abort reason; nullptr = the trial completes
};
const Fault kFaults[] = {
    {"garbage 50 %", "garbage 0.5", "garbage 0", nullptr},
    {"truncation 50 %", "truncate 0.5", "truncate 0", nullptr},
    {"dropped frames 50 %", "drop 0.5", "drop 0", nullptr},
    {"burst of 300 frames", "burst 300", "status", nullptr},
    {"overload", "overload on", "overload off", "overload"},
    {"silent indicator", "silence on", "silence off", "no frame from the indicator"},
    {"indicator unplugged", "unplug indicator", "replug indicator", "indicator"},
    {"stand unplugged", "unplug stand", "replug stand", "stand"},
    {"mute stand", "stand-mute on", "stand-mute off", "stand"},
};
}  // namespace

class SerialChaos : public RigTest {};

TEST_F(SerialChaos, RandomFaultsAtRandomMoments) {
  const int trials = env_int("RIG_CHAOS_TRIALS", 12);
  const unsigned seed = static_cast<unsigned>(env_int("RIG_CHAOS_SEED", 4242));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, std::size(kFaults) - 1);
  std::uniform_int_distribution<int> moment_ms(0, 1500);
  std::printf("serial chaos: %d trials, seed %u (RIG_CHAOS_TRIALS, RIG_CHAOS_SEED)\n", trials, seed);
  start_emulator(kEmulator);
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());
  std::map<std::string, int> injected, completed, aborted;
  for (int t = 0; t < trials && !HasFatalFailure(); ++t) {
    // Every kind once before any repeats, then at random.
    const Fault& f = kFaults[t < static_cast<int>(std::size(kFaults)) ? static_cast<std::size_t>(t) : pick(rng)];
    const int at_ms = moment_ms(rng);
    ASSERT_EQ(emu("set surface-mm " + std::to_string(emu_status().value("absolute_travel_mm", 0.0) - 3.0)), "ok");
    // rigd refuses a start on a preload (a cone left in the soil by an aborted trial): let it
    // read frames of the moved soil first (100 ms = 20 frames) rather than the last old one.
    std::this_thread::sleep_for(100ms);
    bool done = false;
    std::thread injector;
    json fin = start_and_follow(spec, "rel-short", [&](const json& ev) {
      if (!done && ev.value("event", "") == "phase" && ev.value("phase", "") == "approach") {
        done = true;
        injector = std::thread([&, at_ms] {
          std::this_thread::sleep_for(std::chrono::milliseconds(at_ms));
          emu(f.inject);
        });
      }
    }, 60s);
    if (injector.joinable()) injector.join();
    ++injected[f.kind];
    const std::string outcome = fin.value("status", "");
    const std::string reason = fin.value("reason", "");
    if (f.reason) {
      // A dangerous fault may also land after the trial ended (a short trial, a late moment).
      if (outcome == "aborted") {
        ++aborted[f.kind];
        EXPECT_NE(reason.find(f.reason), std::string::npos) << f.kind << ": " << reason;
      } else {
        ++completed[f.kind];
      }
    } else {
      EXPECT_EQ(outcome, "completed") << f.kind << ": " << fin.dump();
      ++(outcome == "completed" ? completed : aborted)[f.kind];
    }
    EXPECT_TRUE(rigd_->running()) << f.kind;
    const auto id = fin.value("trial_id", 0L);
    const auto c1 = read_counts(db_path_, id);
    EXPECT_EQ(c1.force, fin.value("force_samples", -1L)) << f.kind << ": samples dropped";
    EXPECT_EQ(c1.position, fin.value("position_samples", -1L)) << f.kind;
    EXPECT_EQ(c1.status, outcome) << f.kind;
    const std::string cleared = emu(f.clear);  // "status" (a burst clears itself) answers JSON
    ASSERT_TRUE(cleared == "ok" || cleared.front() == '{') << f.clear << ": " << cleared;
    wait_connected();
    // Never resumed: nothing more is added to the trial once the fault is gone.
    std::this_thread::sleep_for(500ms);
    const auto c2 = read_counts(db_path_, id);
    EXPECT_EQ(c2.force, c1.force) << f.kind << ": the trial was resumed";
    EXPECT_EQ(status().value("state", ""), "idle") << f.kind;
    // And the crosshead is at rest.
    std::string dir;
    for (int i = 0; i < 30 && (dir = emu_status().value("direction", "")) != "stopped"; ++i)
      std::this_thread::sleep_for(100ms);
    EXPECT_EQ(dir, "stopped") << f.kind << ": the crosshead still moves after the fault cleared";
  }
  for (const auto& [k, n] : injected)
    std::printf("serial chaos: %-22s injected %d, trial completed %d, aborted %d\n", k.c_str(), n, completed[k],
                aborted[k]);
}
