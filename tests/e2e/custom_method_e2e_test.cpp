// A custom method made with `rig method add|copy` and run with `rig run`, over the
// emulated rig (rig-emulate <-> rigd <-> SQLite on pseudo-terminals): the stand moves at
// the method's speeds to its depth, and `rig run --method NAME` runs NAME's latest version.
#include <sys/wait.h>

#include <cstdio>

#include "rig/common/units.hpp"
#include "rig/test/files.hpp"
#include "rig/test/rig_fixture.hpp"

using namespace rig;
using namespace rig::test;
using nlohmann::json;

namespace {

const char* const kSoil = kQuietLinearSoil;

// Penetration 100 mm/min to 5 mm, extraction 60 mm/min (v1; the run uses v2's 20 mm/min).
// A fast approach and a short park keep the trial near 20 s.
const char* kMethodToml =
    "name = \"slow-100\"\n"
    "description = \"e2e: 100 mm/min to 5 mm\"\n"
    "approach_speed_mm_min = 120.0\n"
    "penetration_speed_mm_min = 100.0\n"
    "penetration_depth_mm = 5.0\n"
    "extraction_speed_mm_min = 60.0\n"
    "extraction_overtravel_mm = 2.0\n"
    "return_speed_mm_min = 300.0\n"
    "return_height_mm = 3.0\n";

struct Run {
  int rc = -1;
  std::string out;  // stdout and stderr
};

Run rig_cli(const std::string& args) {
  Run r;
  const std::string cmd = std::string("'") + RIG_BIN + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Least-squares slope of travel against time (mm/min) over the stand readings between
// two phase starts, leaving out `trim` of the window at each end (a reading can be one
// poll late at a phase change). Returns the slope and the number of readings used.
std::pair<double, int> travel_slope_mm_min(const common::RawTrialData& raw, common::Phase from, common::Phase to,
                                           double trim = 0.1) {
  std::int64_t t_from = 0, t_to = 0;
  for (const auto& e : raw.phases) {
    if (e.phase == from) t_from = e.mono_ns;
    if (e.phase == to) t_to = e.mono_ns;
  }
  const std::int64_t margin = static_cast<std::int64_t>((t_to - t_from) * trim);
  double n = 0, st = 0, sx = 0, stt = 0, stx = 0;
  for (const auto& p : raw.position) {
    if (p.mono_ns < t_from + margin || p.mono_ns > t_to - margin) continue;
    const double t = (p.mono_ns - t_from) * 1e-9;
    n += 1, st += t, sx += p.travel_mm, stt += t * t, stx += t * p.travel_mm;
  }
  if (n < 3) return {0.0, static_cast<int>(n)};
  return {(n * stx - st * sx) / (n * stt - st * st) * 60.0, static_cast<int>(n)};
}

}  // namespace

TEST_F(RigTest, ACustomMethodFromRigMethodAddRunsAtItsSpeedsToItsDepth) {
  start_emulator(kSoil);
  start_daemon("[indicator]\nbaud = 115200\n");
  wait_connected();
  const auto spec = add_specimen();
  const std::string db = "--db '" + db_path_ + "' ";

  const auto toml_path = dir_ / "slow-100.toml";
  write_file(toml_path, kMethodToml);
  auto add = rig_cli(db + "method add '" + toml_path.string() + "'");
  ASSERT_EQ(add.rc, 0) << add.out;
  EXPECT_NE(add.out.find("method slow-100 v1 added"), std::string::npos) << add.out;
  auto copy = rig_cli(db + "method copy slow-100 slow-100 --set extraction_speed_mm_min=20");
  ASSERT_EQ(copy.rc, 0) << copy.out;
  EXPECT_NE(copy.out.find("method slow-100 v2 added"), std::string::npos) << copy.out;

  // `rig run --method slow-100`: the latest version, v2.
  auto run = rig_cli("--socket '" + socket_path_ + "' run --specimen " + std::to_string(spec) +
                     " --method slow-100 --json --yes");
  ASSERT_EQ(run.rc, 0) << run.out;
  const auto brace = run.out.rfind("\n{");
  ASSERT_NE(brace, std::string::npos) << run.out;
  const json fin = json::parse(run.out.substr(brace + 1, run.out.find('\n', brace + 1) - brace - 1));
  ASSERT_EQ(fin.value("status", ""), "completed") << run.out;

  auto store = open_store();
  const auto id = fin.value("trial_id", 0L);
  const auto trial = store->trial(id);
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->method_name, "slow-100");
  EXPECT_EQ(trial->method_version, 2);
  EXPECT_EQ(store->trial_count_of_method(trial->method_id), 1);

  // The stand's own readings: down at 100 mm/min, up at 20 mm/min. The emulated crosshead
  // starts and stops at once; the 2 % allows for the pty latency of the readings'
  // timestamps (a few ms over the 3 s and 15 s windows).
  const auto raw = store->load_raw(id);
  const auto [pen, n_pen] = travel_slope_mm_min(raw, common::Phase::penetration, common::Phase::hold);
  const auto [ext, n_ext] = travel_slope_mm_min(raw, common::Phase::extraction, common::Phase::return_home);
  EXPECT_GT(n_pen, 50);  // 2.4 s of 20 ms polls
  EXPECT_GT(n_ext, 250);
  RecordProperty("penetration_mm_min", std::to_string(pen));
  RecordProperty("extraction_mm_min", std::to_string(ext));
  EXPECT_NEAR(pen, -100.0, 2.0) << n_pen << " readings";
  EXPECT_NEAR(ext, 20.0, 0.4) << n_ext << " readings";
  // Depth: 5 mm below contact, late by at most two stand polls at 100 mm/min
  // (2 x 20 ms x 1.67 mm/s = 0.07 mm).
  double min_travel = 0;
  for (const auto& p : raw.position) min_travel = std::min(min_travel, p.travel_mm);
  ASSERT_TRUE(trial->contact_travel_mm);
  const double depth_mm = *trial->contact_travel_mm - min_travel;
  RecordProperty("depth_mm", std::to_string(depth_mm));
  EXPECT_GE(depth_mm, 5.0 - 0.01) << "contact " << *trial->contact_travel_mm << ", lowest " << min_travel;
  EXPECT_LE(depth_mm, 5.0 + 0.07 + 0.01) << "contact " << *trial->contact_travel_mm << ", lowest " << min_travel;

  // NAME@V picks a version; one that does not exist is refused before anything moves.
  EXPECT_NE(start(spec, "slow-100@3").value("error", "").find("no method named 'slow-100@3'"), std::string::npos);
  EXPECT_NE(start(spec, "paper-500@2").value("error", "").find("only version 1"), std::string::npos);
  EXPECT_NE(start(spec, "slow-100@x").value("error", "").find("positive integer"), std::string::npos);

  // `rig method list` now shows v2 used by one trial.
  auto list = rig_cli(db + "method list --json");
  ASSERT_EQ(list.rc, 0) << list.out;
  const auto listed = json::parse(list.out.substr(list.out.find('[')));
  int v2_trials = -1;
  for (const auto& m : listed)
    if (m.value("name", "") == "slow-100" && m.value("version", 0) == 2) v2_trials = m.value("trials", -1);
  EXPECT_EQ(v2_trials, 1) << list.out;
}
