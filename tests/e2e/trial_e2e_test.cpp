// A whole trial over real pseudo-terminals: rig-emulate <-> rigd <-> SQLite.
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <vector>

#include "rig/common/alignment.hpp"
#include "rig/common/analysis.hpp"
#include "rig/common/units.hpp"
#include "rig/test/files.hpp"
#include "rig/test/rig_fixture.hpp"

using namespace rig;
using namespace rig::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

const char* const kSoil = kQuietLinearSoil;
}  // namespace

TEST_F(RigTest, CompletesATrialWhosePeaksMatchTheEmulatorsLaw) {
  start_emulator(kSoil);
  start_daemon("[indicator]\nbaud = 115200\n");
  auto st = wait_connected();
  EXPECT_GT(st["indicator"].value("frame_rate_hz", 0.0), 60.0);  // A/D 100/s, 115200 baud
  const auto spec = add_specimen();
  add_method(quick_method());

  std::vector<std::string> phases;
  json fin = start_and_follow(spec, "e2e-quick", [&](const json& ev) {
    if (ev.value("event", "") == "phase") phases.push_back(ev.value("phase", ""));
  });
  ASSERT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_EQ(phases, (std::vector<std::string>{"zeroing", "approach", "penetration", "hold", "extraction", "return", "done"}));

  auto store = open_store();
  const auto id = fin.value("trial_id", 0L);
  auto trial = store->trial(id);
  ASSERT_TRUE(trial) << fin.dump() << " trials in the db: " << store->list_trials().size();
  EXPECT_EQ(trial->status, db::TrialStatus::completed);
  EXPECT_GT(trial->n_force, 500);
  EXPECT_GT(trial->n_position, 300);

  // The law's compressive peak is Fc(z_max) at the deepest point the cone reached. The
  // stand's travel at the deepest reading gives z_max (the stop comes after a poll, so
  // take the emulator's own record when it has one).
  auto raw = store->load_raw(id);
  double min_travel = 0;
  for (auto& p : raw.position) min_travel = std::min(min_travel, p.travel_mm);
  const double z_max = -3.0 - min_travel;
  // Stopped at the method's depth, late by at most two stand polls at 500 mm/min (2 x 20 ms
  // x 8.3 mm/s = 0.33 mm): the reading that crosses the depth is up to one poll old, and on
  // a loaded machine the stop may go out a poll later (0.300000000000001 mm was seen in CI).
  EXPECT_NEAR(z_max, 10.0, 0.4);
  auto res = common::analyse(common::align(raw));
  const double step = common::kIndicatorResolution_n;
  // Fc(z) = 4 N/mm x z; the stand's last reading lags the stop by < 1 poll (20 ms x 8.3 mm/s).
  EXPECT_NEAR(res.compressive_n, 4.0 * z_max, step + 4.0 * 0.17) << "z_max " << z_max;
  EXPECT_NEAR(res.adhesive_n, 1.5, step);
  EXPECT_NEAR(fin.value("compressive_n", 0.0), res.compressive_n, 1e-9);
  EXPECT_NEAR(fin.value("adhesive_n", 0.0), res.adhesive_n, 1e-9);
  // Contact: the 0.5 N threshold is met 0.125 mm into the soil, at travel -3.125 mm. The
  // displayed force moves in 0.196 N steps (0.049 mm of this soil) and the frame and the
  // travel reply each carry up to a few ms of pty latency (2 mm/s x 10 ms = 0.02 mm).
  ASSERT_TRUE(trial->contact_travel_mm);
  EXPECT_NEAR(*trial->contact_travel_mm, -3.125, 0.08);
  // The displacement at the compressive peak is the depth below contact.
  EXPECT_NEAR(res.compressive_at_mm, 10.0, 0.3);
  auto stored = store->results(id);
  ASSERT_TRUE(stored);
  EXPECT_DOUBLE_EQ(stored->results.compressive_n, res.compressive_n);

  // The emulator's own record of the cycle: the law's peaks at the deepest point the
  // cone really reached (between two of rigd's polls).
  auto es = emu_status();
  const double law_c = es["cycle"].value("law_compressive_peak_n", 0.0);
  EXPECT_NEAR(res.compressive_n, law_c, step) << es.dump();
  EXPECT_NEAR(-res.adhesive_n, es["cycle"].value("law_adhesive_peak_n", 0.0), step) << es.dump();
  // The stand is parked and stopped.
  EXPECT_EQ(es.value("direction", ""), "stopped") << es.dump();

  // Excluded by `rig trial exclude` while rigd holds the database, the trial leaves `rig series`.
  const std::string rig = std::string("'") + RIG_BIN + "' --db '" + db_path_ + "' ";
  auto series = [&] { return json::parse(capture(rig + "series --json 2>&1")); };
  ASSERT_EQ(series().size(), 1u);
  EXPECT_EQ(std::system((rig + "trial exclude " + std::to_string(id) + " --reason e2e >/dev/null").c_str()), 0);
  EXPECT_TRUE(series().empty());

  // Corrected after that trial used it (`rig specimen edit`), the specimen lives on as a new
  // version: rigd refuses a start on the old one and names the new one.
  const std::string edited = capture(rig + "specimen edit " + std::to_string(spec) + " --notes 're-weighed' 2>&1");
  const auto current = open_store()->specimen(spec)->superseded_by_id;
  ASSERT_TRUE(current) << edited;
  auto refused = start(spec, "e2e-quick");
  EXPECT_FALSE(refused.value("ok", true)) << refused.dump();
  EXPECT_NE(refused.value("error", "").find("current version is specimen " + std::to_string(*current)),
            std::string::npos)
      << refused.dump();
}

TEST_F(RigTest, RefusesAFrameRateTooCoarseForTheMethod) {
  // Menu 2202's factory default: 50 x 10 ms = 2 frames/s.
  start_emulator("[indicator]\ninterval = 50\n");
  start_daemon("[daemon]\nframe_rate_window_ms = 3000\n");
  wait_connected(20s);
  const auto spec = add_specimen();
  auto r = start(spec, "paper-500");
  EXPECT_FALSE(r.value("ok", true));
  const std::string err = r.value("error", "");
  EXPECT_NE(err.find("2202"), std::string::npos) << err;
  EXPECT_TRUE(open_store()->list_trials().empty());
}

// A port that can never be a serial port stops start-up (exit 2) with the file, the section
// and the reason; one that is only absent is waited for (the next test).
TEST_F(RigTest, PortsThatCanNeverBeSerialStopStartUpWithTheReason) {
  const std::string folder = (dir_ / "a-folder").string();
  std::filesystem::create_directories(folder);
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"stand", "", "no port given"},
      {"indicator", "/dev/null", "'mem' subsystem"},
      {"stand", folder, "is a folder"},
      {"indicator", "usb:ZZZZ:1234", "expected usb:VVVV:PPPP"},
  };
  int n = 0;
  for (const auto& [section, port, why] : cases) {
    const auto cfg = write_daemon_config("[" + section + "]\nport = \"" + port + "\"\n");
    const auto log = dir_ / ("rigd-" + std::to_string(++n) + ".log");
    Child rigd({RIGD_BIN, "--config", cfg}, log.string());
    EXPECT_EQ(rigd.wait(10s), 2) << section << " port '" << port << "'";
    const std::string text = read_file(log);
    EXPECT_NE(text.find("[" + section + "] port '" + port + "': "), std::string::npos) << text;
    EXPECT_NE(text.find(why), std::string::npos) << text;
  }
}

TEST_F(RigTest, InstrumentsSwitchedOnLaterAreFoundAndTrialsWaitForThem) {
  start_emulator(std::string("absent-until = 2.0\n") + kSoil);
  start_daemon();
  auto s = status();
  EXPECT_FALSE(s["indicator"].value("connected", true));
  const auto spec = add_specimen();
  add_method(quick_method());
  auto r = start(spec, "e2e-quick");
  EXPECT_FALSE(r.value("ok", true));
  EXPECT_NE(r.value("error", "").find("not connected"), std::string::npos) << r.dump();
  wait_connected(15s);
  json fin = start_and_follow(spec, "e2e-quick");
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
}

TEST_F(RigTest, CommandModeIndicatorIsPolledAndZeroedOnCommand) {
  start_emulator(
      "[indicator]\nbaud = 115200\nnoise-steps = 0.0\nmode = \"command\"\n"
      "[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n");
  start_daemon("[indicator]\nmode = \"command\"\nbaud = 115200\npoll_interval_ms = 10\n");
  wait_connected();
  const auto spec = add_specimen();
  add_method(quick_method());
  json fin = start_and_follow(spec, "e2e-quick");
  ASSERT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_NEAR(fin.value("adhesive_n", 0.0), 1.5, common::kIndicatorResolution_n);
  auto t = open_store()->trial(fin.value("trial_id", 0L));
  EXPECT_NE(t->instrument_settings_json.find("ddMZ"), std::string::npos);
}
