#pragma once
// Shared pieces of the reliability suites: the emulator and method set-ups, and
// direct reads of the database file the way an outside tool (sqlite3) would see it.
#include <SQLiteCpp/SQLiteCpp.h>

#include <cstdint>
#include <string>

#include "rig/test/require.hpp"
#include "rig/test/rig_fixture.hpp"

namespace rig::reliability {

// The soil bed of every reliability test, as on the rig: the cone starts 3 mm above the
// soil surface (travel 0, up positive), the bed is 30 mm deep (bottom at -33 mm). rigd's
// soft limits are where a technician sets them for that bed: 3 mm above the container's
// bottom, and 20 mm above the start; the stand's own limit switches sit beyond them
// (-40 / +40 mm), so a soft limit that fails shows as the stand stopping at its switch.
// The unprivileged identity the access tests drop to in a forked child (Debian's nobody
// and nogroup).
inline constexpr unsigned kNobodyUid = 65534;
inline constexpr unsigned kNogroupGid = 65534;

inline constexpr double kSurfaceBelowStartMm = 3.0;
inline constexpr double kSoftLowerMm = -30.0;
inline constexpr double kSoftUpperMm = 20.0;
inline constexpr double kStandLowerLimitMm = -40.0;
// Deepest point of short_method() below its start: the approach to the surface (3 mm)
// plus the penetration (6 mm) and the stop's overrun.
inline constexpr double kTrialDepthMm = 10.0;

// Emulator: 200 frames/s (A/D 200 Hz at 115200 baud), a linear soil 3 mm below the
// crosshead's start, the stand's limit switches at +-40 mm.
inline const char* kEmulator =
    "[indicator]\nbaud = 115200\nadc-rate = 200\n"
    "[stand]\nlower-limit-mm = -40.0\nupper-limit-mm = 40.0\n"
    "[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n";
// rigd: the soft limits of the bed above.
inline const char* kDaemon = "[safety]\nsoft_lower_mm = -30.0\nsoft_upper_mm = 20.0\n";

// A ~3 s trial with every stage of paper-500: approach 3 mm at 300 mm/min, 6 mm at
// 500 mm/min, out at 300 mm/min, back up.
common::TestMethod short_method();

// The suites that run trial after trial: a killed trial (or one aborted on an instrument
// fault) leaves the crosshead where it was; `rig stand return` brings it back above the
// last contact (rigd refuses a start below it), so it walks down the bed. Before each trial the soil surface is put 3 mm
// below the crosshead; once the next trial could reach the soft lower limit the emulator
// is restarted (a fresh stand at travel 0, rigd finds the new ports by itself).
class ReliabilityTest : public test::RigTest {
 protected:
  // Returns the crosshead's travel, the next trial's start.
  double place_soil_below_crosshead();
  void return_above_last_contact();
};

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
