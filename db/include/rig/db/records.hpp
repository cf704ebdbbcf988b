#pragma once
// Rows of the SoilRig database as C++ values. The physical types are rig::common's; these
// add the identity and bookkeeping the store keeps around them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/analysis.hpp"
#include "rig/common/curve.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/method.hpp"
#include "rig/common/specimen.hpp"

namespace rig::db {

using Id = std::int64_t;

struct SpecimenRecord {
  Id id = 0;
  common::Specimen specimen;
  std::string created_at;  // ISO 8601 UTC
  // Versions (schema v4): the row this one corrects, and the row that corrects this one.
  std::optional<Id> supersedes_id, superseded_by_id;
  // Derived from masses and geometry (common::Specimen), never stored as inputs.
  double dry_bulk_density_g_cm3() const { return specimen.dry_bulk_density_g_cm3(); }
  double wet_bulk_density_g_cm3() const { return specimen.wet_bulk_density_g_cm3(); }
};

struct MethodRecord {
  Id id = 0;
  common::TestMethod method;
  std::string json;        // exactly as stored (common::to_json)
  std::string created_at;  // ISO 8601 UTC
};

// Who asked for a change, as the kernel says: the process's effective uid, or the peer
// uid of a control-socket client (SO_PEERCRED), with the passwd name of that uid. The
// operator name a client sends is extra and unchecked; this is the record.
struct Caller {
  std::int64_t uid = -1;  // -1: unknown (rows from before schema v3)
  std::string user;
};
Caller caller_of_uid(std::int64_t uid);  // getpwuid_r; "uid N" when it has no passwd entry
Caller this_process_caller();            // geteuid(), or the user who ran sudo (SUDO_UID)

// What Store::edit_specimen did: changed the row in place (no trial used it), made a new
// version (a trial used it: that row and its trials stay as they were), or nothing (the
// values given are the stored ones). id holds the values given.
struct SpecimenEdit {
  enum class Kind { in_place, new_version, unchanged };
  Kind kind = Kind::unchanged;
  Id id = 0;
  std::vector<std::string> changed;  // column names, e.g. "height_mm"
};

// One appended exclusion decision (schema v4, table trial_exclusions); the latest row per
// trial decides whether it counts in replicate series, calibration and validation.
struct ExclusionRecord {
  Id id = 0;
  Id trial_id = 0;
  bool excluded = false;  // false: included again
  std::string reason;
  std::int64_t wall_ns = 0;
  std::string at;  // ISO 8601 UTC
  std::string operator_name;
  Caller caller;
};

enum class TrialStatus { running, completed, aborted };
std::string_view to_string(TrialStatus s);
std::optional<TrialStatus> trial_status_from_string(std::string_view s);

// What begin_trial needs. Empty build_id means common::build_id(); started_wall_ns 0 = now.
struct TrialStart {
  Id specimen_id = 0;
  Id method_id = 0;
  std::string operator_name;               // who runs it (empty: the OS user)
  std::optional<Caller> caller;             // who asked (empty: this process, Store::set_caller)
  std::string instrument_settings_json = "{}";  // ports, baud, frame format, measured rate...
  std::string build_id;
  std::int64_t started_wall_ns = 0;
};

struct TrialRecord {
  Id id = 0;
  Id specimen_id = 0;
  Id method_id = 0;
  std::string specimen_label, texture;
  double water_content_pct = 0;  // the specimen's (target, dry basis)
  std::string method_name;
  int method_version = 0;
  TrialStatus status = TrialStatus::running;
  std::string abort_reason;  // empty unless aborted
  std::int64_t started_wall_ns = 0;
  std::optional<std::int64_t> ended_wall_ns;
  std::string started_at, ended_at;  // ISO 8601 UTC ("" while running)
  std::string operator_name, os_user;
  Caller caller;  // who started it (schema v3; uid -1 before)
  std::string instrument_settings_json;
  std::string build_id;
  std::optional<double> contact_travel_mm;  // stand travel at the contact point
  std::optional<std::int64_t> t0_mono_ns;   // curve time origin (contact), host monotonic
  // The exclusion in force (latest decision excluded = 1), empty when the trial counts.
  std::optional<ExclusionRecord> exclusion;
  // Sample counts (seq is contiguous from 0 per trial, so these are MAX(seq)+1: O(log n)).
  std::int64_t n_force = 0, n_position = 0, n_phase = 0;
};

// Results version: bump when common::align / common::analyse change what they compute,
// so stored results can be told apart from recomputed ones.
inline constexpr int kResultsAlgorithmVersion = 1;

struct ResultsRecord {
  Id trial_id = 0;
  int algorithm_version = kResultsAlgorithmVersion;
  std::string computed_at;
  common::TrialResults results;
};

// A replicate series: completed, not excluded trials of one condition (texture, water
// content, method). A peak whose phase did not happen in a trial is not a replicate of it.
struct SeriesKey {
  std::string texture;
  double water_content_pct = 0;
  std::string method_name;
  int method_version = 0;
  double penetration_speed_mm_min = 0;
};
struct ReplicateSeries {
  SeriesKey key;
  std::vector<Id> trial_ids;
  std::vector<Id> excluded_trial_ids;  // completed trials of the condition left out
  common::Summary compressive_n, adhesive_n;
};

struct AuditEntry {
  Id id = 0;
  std::int64_t wall_ns = 0;
  std::string at;          // ISO 8601 UTC
  std::string operator_name, os_user;
  Caller caller;           // who asked (schema v3; uid -1 before)
  std::string action;      // "method.added", "specimen.added", "trial.started", ...
  std::optional<Id> trial_id;
  std::string details_json;
};

// ---- the twin's side ----

// A measured series from the literature (peak values only, no curves), e.g. the paper's
// Table 10. kind is always "reference" so it is never mistaken for a trial.
struct ReferenceSeries {
  Id id = 0;
  std::string texture;
  double water_content_pct = 0;
  double penetration_speed_mm_min = 0;
  double extraction_speed_mm_min = 0;
  double compressive_n = 0;
  std::optional<double> compressive_sd_n;
  double adhesive_n = 0;
  std::optional<double> adhesive_sd_n;
  std::optional<int> n;          // replicates behind the mean, if known
  std::string source;            // e.g. "paper Table 10"
  std::string kind = "reference";
  std::string imported_at;
};

// One DEM run. The curve (decimate it first, common::decimate) is stored as rows of
// sim_curve_points (run_id, idx, t_s, displacement_mm, force_n, phase) so the stock
// sqlite3 can read it.
struct SimulationRun {
  Id id = 0;
  std::optional<Id> trial_id;        // the trial it replays, if any
  std::optional<Id> calibration_id;  // the calibration its parameters came from, if any
  std::string purpose;               // "replay", "calibrate", "validate", ...
  std::string texture;
  double water_content_pct = 0;
  Id method_id = 0;
  std::string parameters_json = "{}";
  std::uint64_t seed = 0;
  std::string build_id;              // empty: common::build_id()
  double wall_s = 0;
  double compressive_n = 0;
  double adhesive_n = 0;
  std::string created_at;
  common::Curve curve;               // filled by simulation_run(id, true)
};

// A named, immutable calibration. payload_json is an object; by convention (rig calibrate writes it):
//   {"conditions":[{"texture":..,"water_content_pct":..,"surface_energy_j_m2":..,
//     "pull_off_force_n":..,"fit_error":..,...}],
//    "mapping":{"<texture>":{"surface_energy_j_m2":[coefficients or knots],...}}, ...}
// The store checks it is a JSON object and never changes it.
struct CalibrationRecord {
  Id id = 0;
  std::string name;
  std::string created_at;
  std::string payload_json;
  bool active = false;
};

}  // namespace rig::db
