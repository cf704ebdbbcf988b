#pragma once
// Shared pieces of the reliability suites: the emulator and method set-ups, and
// direct reads of the database file the way an outside tool (sqlite3) would see it.
#include <SQLiteCpp/SQLiteCpp.h>

#include <cstdint>
#include <string>

#include "rig/test/rig_fixture.hpp"

namespace rig::reliability {

// Emulator: 200 frames/s (A/D 200 Hz at 115200 baud), a linear soil 3 mm below the
// crosshead's start, stand limits far away so the crosshead can walk down over many trials.
inline const char* kEmulator =
    "[indicator]\nbaud = 115200\nadc-rate = 200\n"
    "[stand]\nlower-limit-mm = -990.0\nupper-limit-mm = 990.0\n"
    "[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n";
// rigd: soft limits to match.
inline const char* kDaemon = "[safety]\nsoft_lower_mm = -990.0\nsoft_upper_mm = 990.0\n";

// A ~3 s trial with every stage of paper-500: approach 3 mm at 300 mm/min, 6 mm at
// 500 mm/min, out at 300 mm/min, back up.
common::TestMethod short_method();

struct Counts {
  std::int64_t force = 0, position = 0, phase = 0;
  std::int64_t force_max_seq = -1, position_max_seq = -1;
  std::int64_t last_force_mono_ns = 0;
  std::string status, reason;
};
// One read transaction on a fresh connection (read-only: the daemon may be writing).
Counts read_counts(const std::string& db_path, std::int64_t trial_id);
// PRAGMA integrity_check on a fresh read-write connection (recovers the WAL after a kill).
std::string integrity_check(const std::string& db_path);
// Last phase recorded for the trial ("" if none).
std::string last_phase(const std::string& db_path, std::int64_t trial_id);

std::int64_t mono_ns();
int env_int(const char* name, int fallback);

}  // namespace rig::reliability
