#include "reliability.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <thread>

namespace rig::reliability {

common::TestMethod short_method() {
  auto m = *common::find_builtin_method("paper-500");
  m.name = "rel-short";
  m.version = 1;
  m.description = "reliability tests: 6 mm at 500 mm/min, out at 300 mm/min";
  m.approach_speed_mm_min = 300.0;
  m.penetration_depth_mm = 6.0;
  m.extraction_speed_mm_min = 300.0;
  m.extraction_overtravel_mm = 2.0;
  m.return_speed_mm_min = 600.0;
  m.return_height_mm = 2.0;
  return m;
}

// rigd refuses a start below the last trial's contact point and while it moves the stand
// (the retreat after an abort): wait for the crosshead to rest, then `rig stand return`
// (the technician's fix after a killed trial) at 300 mm/min, followed to its end. A refusal
// for instruments not connected yet (rigd just restarted) is retried for 10 s.
void ReliabilityTest::return_above_last_contact() {
  for (int i = 0, still = 0; i < 200 && still < 3; ++i) {
    still = emu_status().value("direction", "") == "stopped" ? still + 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (int attempt = 0; attempt < 50; ++attempt) {
    cli::ControlClient c(socket_path_);
    c.request({{"cmd", "subscribe"}});
    auto r = c.request({{"cmd", "stand"}, {"action", "return"}, {"speed_mm_min", 300.0}});
    if (!r.value("ok", false)) {
      const std::string err = r.value("error", "");
      if (err.find("not connected") == std::string::npos && err.find("moving") == std::string::npos) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    if (r.value("done", false)) return;
    const long id = r.value("motion_id", 0L);
    for (int i = 0; i < 60; ++i) {
      auto ev = c.next(500);
      if (ev && ev->value("event", "") == "stand" && ev->value("motion_id", 0L) == id) return;
      if (c.closed()) return;
    }
    ADD_FAILURE() << "rig stand return did not end within 30 s";
    return;
  }
}

double ReliabilityTest::place_soil_below_crosshead() {
  return_above_last_contact();
  double travel = emu_status().value("absolute_travel_mm", 0.0);
  if (travel - kTrialDepthMm < kSoftLowerMm + 2.0) {
    stop_daemon(SIGTERM);
    emu_.reset();
    start_emulator(kEmulator);
    start_daemon(kDaemon);
    wait_connected();
    travel = emu_status().value("absolute_travel_mm", 0.0);
  }
  EXPECT_EQ(emu("set surface-mm " + std::to_string(travel - kSurfaceBelowStartMm)), "ok");
  // rigd refuses a start on a preload (a cone left in the soil by an aborted trial): let it
  // read frames of the moved soil first (100 ms = 20 frames) rather than the last old one.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return travel;
}

Counts read_counts(const std::string& db_path, std::int64_t trial_id) {
  SQLite::Database db(db_path, SQLite::OPEN_READONLY, 5000);
  SQLite::Transaction tx(db);  // one snapshot for all the counts
  Counts c;
  SQLite::Statement f(db, "SELECT count(*), coalesce(max(seq), -1), coalesce(max(mono_ns), 0) FROM force_samples WHERE trial_id = ?");
  f.bind(1, trial_id);
  f.executeStep();
  c.force = f.getColumn(0).getInt64();
  c.force_max_seq = f.getColumn(1).getInt64();
  c.last_force_mono_ns = f.getColumn(2).getInt64();
  SQLite::Statement p(db, "SELECT count(*), coalesce(max(seq), -1) FROM position_samples WHERE trial_id = ?");
  p.bind(1, trial_id);
  p.executeStep();
  c.position = p.getColumn(0).getInt64();
  c.position_max_seq = p.getColumn(1).getInt64();
  SQLite::Statement e(db, "SELECT count(*) FROM phase_events WHERE trial_id = ?");
  e.bind(1, trial_id);
  e.executeStep();
  c.phase = e.getColumn(0).getInt64();
  SQLite::Statement t(db, "SELECT status, coalesce(abort_reason, '') FROM trials WHERE id = ?");
  t.bind(1, trial_id);
  if (t.executeStep()) {
    c.status = t.getColumn(0).getString();
    c.reason = t.getColumn(1).getString();
  }
  return c;
}

std::string integrity_check(const std::string& db_path) {
  SQLite::Database db(db_path, SQLite::OPEN_READWRITE, 5000);
  SQLite::Statement q(db, "PRAGMA integrity_check");
  std::string out;
  while (q.executeStep()) out += (out.empty() ? "" : "; ") + q.getColumn(0).getString();
  return out;
}

std::string last_phase(const std::string& db_path, std::int64_t trial_id) {
  SQLite::Database db(db_path, SQLite::OPEN_READONLY, 5000);
  SQLite::Statement q(db, "SELECT phase FROM phase_events WHERE trial_id = ? ORDER BY seq DESC LIMIT 1");
  q.bind(1, trial_id);
  return q.executeStep() ? q.getColumn(0).getString() : std::string();
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::atoi(v);
}

}  // namespace rig::reliability
