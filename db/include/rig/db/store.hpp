#pragma once
// The SoilRig store: specimens, methods, trials, raw samples, results, replicate series,
// the audit log, and the twin's reference series, simulation runs and calibrations.
//
// One Store = one connection; use it from one thread. Write transactions are BEGIN
// IMMEDIATE (wait for the write lock up front, under the busy timeout) so that a commit by
// the daemon's SampleWriter in between can never fail them with SQLITE_BUSY_SNAPSHOT. The daemon's sample stream goes
// through SampleWriter (its own thread and connection), not through append_*().
// Raw sample tables are append-only (triggers refuse UPDATE and DELETE); results are
// derived and recomputed from the raw samples, never written into them.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/samples.hpp"
#include "rig/db/database.hpp"
#include "rig/db/records.hpp"

namespace rig::db {

// Raised for a logical error: unknown id, immutable record changed, invalid input.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The OS user running this process ($USER, else the passwd entry of the effective uid).
std::string os_user_name();

class Store {
 public:
  explicit Store(Database db);
  static Store open(const std::string& path, OpenMode mode = OpenMode::read_write);

  Database& database() { return db_; }
  SQLite::Database& sql() { return db_.sql(); }

  // Who is recorded in the audit log (and as a trial's operator when TrialStart has none).
  void set_operator(std::string name) { operator_ = std::move(name); }
  const std::string& operator_name() const { return operator_; }
  // Whose uid goes with the changes (default: this process's effective uid).
  void set_caller(Caller c) { caller_ = std::move(c); }
  const Caller& caller() const { return caller_; }

  // ---- specimens ----
  Id add_specimen(const common::Specimen& s);  // validate()s first; audited
  std::optional<SpecimenRecord> specimen(Id id);
  std::vector<SpecimenRecord> list_specimens();

  // ---- methods (immutable per name+version) ----
  // Inserts the method if (name, version) is new and returns its id; returns the existing
  // id if the stored JSON is identical; throws StoreError if it differs.
  Id ensure_method(const common::TestMethod& m);
  std::optional<MethodRecord> method(Id id);
  std::optional<MethodRecord> find_method(std::string_view name, std::optional<int> version = {});
  std::vector<MethodRecord> list_methods();
  // A custom method (`rig method add|copy`): stored as version 1 of a new name, or as the
  // latest version + 1 when its content differs from the latest; the version in `m` is
  // ignored. Same content as the latest: nothing is written (created = false). Built-in
  // names (common::builtin_methods) and an invalid method throw StoreError. Audited as
  // "method.added" with the caller.
  struct MethodAdded {
    MethodRecord record;
    bool created = false;
  };
  MethodAdded add_method_version(const common::TestMethod& m);
  std::int64_t trial_count_of_method(Id method);  // trials of any status that used it

  // ---- trials ----
  Id begin_trial(const TrialStart& t);  // status running; audited
  // Stand travel at contact and the curve's time origin (contact), once known.
  void set_contact(Id trial, double contact_travel_mm, std::int64_t t0_mono_ns);
  void complete_trial(Id trial, std::int64_t ended_wall_ns = 0);  // running -> completed
  void abort_trial(Id trial, std::string_view reason, std::int64_t ended_wall_ns = 0);  // running -> aborted
  // Start-up recovery: every trial still `running` is aborted with `reason`, ended at its
  // newest force or position sample (its start if it has none). Returns how many.
  int abort_running_trials(std::string_view reason);
  std::optional<TrialRecord> trial(Id id);
  std::vector<TrialRecord> list_trials();

  // ---- raw samples (append-only; seq continues from what is stored) ----
  void append_force(Id trial, std::span<const common::ForceSample> s);
  void append_position(Id trial, std::span<const common::PositionSample> s);
  void append_phases(Id trial, std::span<const common::PhaseEvent> s);
  common::RawTrialData load_raw(Id trial);  // ordered by seq; throws StoreError if no trial

  // ---- results (derived) ----
  // common::analyse(common::align(load_raw(trial))) stored as kResultsAlgorithmVersion
  // (replacing an earlier computation of the same version). Returns them.
  common::TrialResults compute_results(Id trial);
  std::optional<ResultsRecord> results(Id trial);  // stored, current algorithm version
  // Stored if present, else computed in memory (works on read-only databases).
  common::TrialResults results_or_compute(Id trial);

  // ---- replicate series over completed trials that are not excluded ----
  std::vector<ReplicateSeries> replicate_series();

  // ---- audit ----
  void audit(std::string_view action, std::string_view details_json = "{}",
             std::optional<Id> trial = std::nullopt);
  std::vector<AuditEntry> audit_log(std::size_t limit = 0);  // newest last; 0 = all

  // ---- reference series ----
  // Idempotent: the same (source, texture, water content, speed) with the same values
  // returns the existing id; different values throw StoreError (reference data is immutable).
  Id add_reference_series(const ReferenceSeries& r);
  // All of them or none (one transaction): the first that add_reference_series would refuse
  // throws and nothing of the batch is stored. Returns the ids in order.
  std::vector<Id> add_reference_series(const std::vector<ReferenceSeries>& batch);
  std::vector<ReferenceSeries> list_reference_series(std::string_view source = {});

  // ---- simulation runs ----
  Id add_simulation_run(const SimulationRun& r);  // stores r.curve as sim_curve_points
  // All of them or none (one transaction); returns the ids in order.
  std::vector<Id> add_simulation_runs(const std::vector<SimulationRun>& runs);
  std::optional<SimulationRun> simulation_run(Id id, bool with_curve = true);
  std::vector<SimulationRun> list_simulation_runs(std::optional<Id> trial = std::nullopt,
                                                  bool with_curve = false);

  // ---- calibrations (immutable, one active) ----
  Id add_calibration(std::string_view name, std::string_view payload_json);
  // The calibration and the runs behind it in one transaction (a workflow killed before it
  // leaves neither): `payload_for` gets the runs' ids in order and returns the payload.
  Id add_calibration(std::string_view name, const std::vector<SimulationRun>& runs,
                     const std::function<std::string(const std::vector<Id>&)>& payload_for);
  std::optional<CalibrationRecord> calibration(std::string_view name);
  std::vector<CalibrationRecord> list_calibrations();
  void set_active_calibration(std::string_view name);  // throws StoreError if unknown
  std::optional<CalibrationRecord> active_calibration();

  // ---- corrections (schema v4; audited with the caller and the values before/after) ----
  // The specimen `id` becomes `s` (validate()d first): in place while no trial uses it,
  // else as a new row superseding it (that row and its trials stay as they were).
  // Throws StoreError for an unknown id or one already superseded (edit the newest).
  SpecimenEdit edit_specimen(Id id, const common::Specimen& s);
  // Appends an exclusion decision. exclude: reason required; a running trial, or one
  // already excluded, is refused. include: refused unless the trial is excluded.
  ExclusionRecord exclude_trial(Id trial, std::string_view reason);
  ExclusionRecord include_trial(Id trial, std::string_view reason = {});
  std::vector<ExclusionRecord> exclusion_history(Id trial);  // oldest first

 private:
  Database db_;
  Id add_reference_series_in_tx(const ReferenceSeries& r);
  std::string operator_;
  Caller caller_ = this_process_caller();
  void require_trial(Id trial);
  void audit_in_tx(std::string_view action, std::string_view details_json, std::optional<Id> trial);
};

}  // namespace rig::db
