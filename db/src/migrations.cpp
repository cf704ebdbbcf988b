#include "migrations.hpp"

namespace rig::db::detail {

namespace {

// v1: acquisition. Times: *_wall_ns are Unix ns (UTC), *_at the same instant
// as ISO 8601 text for people reading the file with the stock sqlite3; mono_ns is the
// host's monotonic clock (alignment, latency).
constexpr std::string_view kV1 = R"SQL(
PRAGMA application_id = 1399804519;

CREATE TABLE specimens (
  id                    INTEGER PRIMARY KEY,
  label                 TEXT NOT NULL DEFAULT '',
  texture               TEXT NOT NULL,
  sand_pct              REAL NOT NULL,
  silt_pct              REAL NOT NULL,
  clay_pct              REAL NOT NULL,
  plastic_limit_pct     REAL NOT NULL,
  liquid_limit_pct      REAL NOT NULL,
  water_content_pct     REAL NOT NULL,   -- target, dry basis
  dry_mass_g            REAL NOT NULL CHECK (dry_mass_g > 0),
  water_mass_g          REAL NOT NULL CHECK (water_mass_g >= 0),
  container_diameter_mm REAL NOT NULL CHECK (container_diameter_mm > 0),
  container_height_mm   REAL NOT NULL CHECK (container_height_mm > 0),
  height_mm             REAL NOT NULL CHECK (height_mm > 0),
  notes                 TEXT NOT NULL DEFAULT '',
  created_wall_ns       INTEGER NOT NULL,
  created_at            TEXT NOT NULL
);
-- Bulk densities are derived, never typed (paper Table 8 from masses and height): volume = pi (d/2)^2 h.
CREATE VIEW specimen_densities AS
SELECT s.*,
  3.141592653589793 * (container_diameter_mm / 20.0) * (container_diameter_mm / 20.0) * (height_mm / 10.0)
    AS volume_cm3,
  dry_mass_g / (3.141592653589793 * (container_diameter_mm / 20.0) * (container_diameter_mm / 20.0) * (height_mm / 10.0))
    AS dry_bulk_density_g_cm3,
  (dry_mass_g + water_mass_g) / (3.141592653589793 * (container_diameter_mm / 20.0) * (container_diameter_mm / 20.0) * (height_mm / 10.0))
    AS wet_bulk_density_g_cm3,
  liquid_limit_pct - plastic_limit_pct AS plasticity_index_pct
FROM specimens s;

CREATE TABLE methods (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  version     INTEGER NOT NULL,
  json        TEXT NOT NULL,       -- common::to_json(TestMethod)
  created_wall_ns INTEGER NOT NULL,
  created_at  TEXT NOT NULL,
  UNIQUE (name, version)
);
CREATE TRIGGER methods_immutable BEFORE UPDATE ON methods
BEGIN SELECT RAISE(ABORT, 'methods are immutable: add a new version'); END;
CREATE TRIGGER methods_no_delete BEFORE DELETE ON methods
BEGIN SELECT RAISE(ABORT, 'methods are immutable: add a new version'); END;

CREATE TABLE trials (
  id                  INTEGER PRIMARY KEY,
  specimen_id         INTEGER NOT NULL REFERENCES specimens(id),
  method_id           INTEGER NOT NULL REFERENCES methods(id),
  status              TEXT NOT NULL DEFAULT 'running'
                        CHECK (status IN ('running', 'completed', 'aborted')),
  abort_reason        TEXT,
  started_wall_ns     INTEGER NOT NULL,
  started_at          TEXT NOT NULL,
  ended_wall_ns       INTEGER,
  ended_at            TEXT,
  operator            TEXT NOT NULL DEFAULT '',
  os_user             TEXT NOT NULL DEFAULT '',
  instrument_settings TEXT NOT NULL DEFAULT '{}',   -- JSON
  build_id            TEXT NOT NULL,
  contact_travel_mm   REAL,
  t0_mono_ns          INTEGER
);
CREATE INDEX trials_by_status ON trials(status);

-- Raw samples, append-only. seq is contiguous from 0 per trial (the writer assigns it).
CREATE TABLE force_samples (
  trial_id  INTEGER NOT NULL REFERENCES trials(id),
  seq       INTEGER NOT NULL,
  mono_ns   INTEGER NOT NULL,
  wall_ns   INTEGER NOT NULL,
  force_n   REAL NOT NULL,
  stable    INTEGER NOT NULL,
  overload  INTEGER NOT NULL,
  net       INTEGER NOT NULL,
  PRIMARY KEY (trial_id, seq)
) WITHOUT ROWID;
CREATE TABLE position_samples (
  trial_id  INTEGER NOT NULL REFERENCES trials(id),
  seq       INTEGER NOT NULL,
  mono_ns   INTEGER NOT NULL,
  wall_ns   INTEGER NOT NULL,
  travel_mm REAL NOT NULL,
  PRIMARY KEY (trial_id, seq)
) WITHOUT ROWID;
CREATE TABLE phase_events (
  trial_id  INTEGER NOT NULL REFERENCES trials(id),
  seq       INTEGER NOT NULL,
  mono_ns   INTEGER NOT NULL,
  phase     TEXT NOT NULL,
  PRIMARY KEY (trial_id, seq)
) WITHOUT ROWID;
CREATE TRIGGER force_samples_no_update BEFORE UPDATE ON force_samples
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;
CREATE TRIGGER force_samples_no_delete BEFORE DELETE ON force_samples
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;
CREATE TRIGGER position_samples_no_update BEFORE UPDATE ON position_samples
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;
CREATE TRIGGER position_samples_no_delete BEFORE DELETE ON position_samples
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;
CREATE TRIGGER phase_events_no_update BEFORE UPDATE ON phase_events
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;
CREATE TRIGGER phase_events_no_delete BEFORE DELETE ON phase_events
BEGIN SELECT RAISE(ABORT, 'raw samples are append-only'); END;

-- Derived from the raw samples (common::analyse(common::align(raw))), recomputable.
CREATE TABLE results (
  trial_id            INTEGER NOT NULL REFERENCES trials(id),
  algorithm_version   INTEGER NOT NULL,
  computed_wall_ns    INTEGER NOT NULL,
  computed_at         TEXT NOT NULL,
  n_samples           INTEGER NOT NULL,
  has_penetration     INTEGER NOT NULL,
  has_extraction      INTEGER NOT NULL,
  compressive_n       REAL NOT NULL,
  compressive_at_mm   REAL NOT NULL,
  adhesive_n          REAL NOT NULL,
  adhesive_at_mm      REAL NOT NULL,
  penetration_work_j  REAL NOT NULL,
  extraction_work_j   REAL NOT NULL,
  PRIMARY KEY (trial_id, algorithm_version)
);

CREATE TABLE audit_log (
  id        INTEGER PRIMARY KEY,
  wall_ns   INTEGER NOT NULL,
  at        TEXT NOT NULL,
  operator  TEXT NOT NULL DEFAULT '',
  os_user   TEXT NOT NULL DEFAULT '',
  action    TEXT NOT NULL,
  trial_id  INTEGER REFERENCES trials(id),
  details   TEXT NOT NULL DEFAULT '{}'   -- JSON
);
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
)SQL";

// v2: the twin's side: reference series, simulation runs, calibrations.
constexpr std::string_view kV2 = R"SQL(
CREATE TABLE reference_series (
  id                       INTEGER PRIMARY KEY,
  kind                     TEXT NOT NULL DEFAULT 'reference' CHECK (kind = 'reference'),
  source                   TEXT NOT NULL,      -- e.g. 'paper Table 10'
  texture                  TEXT NOT NULL,
  water_content_pct        REAL NOT NULL,
  penetration_speed_mm_min REAL NOT NULL,
  extraction_speed_mm_min  REAL NOT NULL,
  compressive_n            REAL NOT NULL,
  compressive_sd_n         REAL,
  adhesive_n               REAL NOT NULL,
  adhesive_sd_n            REAL,
  n                        INTEGER,
  imported_wall_ns         INTEGER NOT NULL,
  imported_at              TEXT NOT NULL,
  UNIQUE (source, texture, water_content_pct, penetration_speed_mm_min)
);
CREATE TRIGGER reference_series_immutable BEFORE UPDATE ON reference_series
BEGIN SELECT RAISE(ABORT, 'reference series are immutable'); END;

CREATE TABLE calibrations (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL UNIQUE,
  created_wall_ns INTEGER NOT NULL,
  created_at      TEXT NOT NULL,
  payload         TEXT NOT NULL     -- JSON object: per-condition values, fit errors, mapping
);
CREATE TRIGGER calibrations_immutable BEFORE UPDATE ON calibrations
BEGIN SELECT RAISE(ABORT, 'calibrations are immutable: store a new one'); END;
CREATE TRIGGER calibrations_no_delete BEFORE DELETE ON calibrations
BEGIN SELECT RAISE(ABORT, 'calibrations are immutable: store a new one'); END;
-- At most one row: which calibration is active.
CREATE TABLE active_calibration (
  slot           INTEGER PRIMARY KEY CHECK (slot = 1),
  calibration_id INTEGER NOT NULL REFERENCES calibrations(id),
  set_wall_ns    INTEGER NOT NULL
);

CREATE TABLE simulation_runs (
  id                INTEGER PRIMARY KEY,
  trial_id          INTEGER REFERENCES trials(id),
  calibration_id    INTEGER REFERENCES calibrations(id),
  purpose           TEXT NOT NULL DEFAULT '',
  texture           TEXT NOT NULL,
  water_content_pct REAL NOT NULL,
  method_id         INTEGER NOT NULL REFERENCES methods(id),
  parameters        TEXT NOT NULL DEFAULT '{}',   -- JSON
  seed              INTEGER NOT NULL,
  build_id          TEXT NOT NULL,
  wall_s            REAL NOT NULL,
  compressive_n     REAL NOT NULL,
  adhesive_n        REAL NOT NULL,
  created_wall_ns   INTEGER NOT NULL,
  created_at        TEXT NOT NULL
);
CREATE INDEX simulation_runs_by_trial ON simulation_runs(trial_id);
-- The run's (decimated) curve, one row per point: readable with the stock sqlite3.
CREATE TABLE sim_curve_points (
  run_id          INTEGER NOT NULL REFERENCES simulation_runs(id),
  idx             INTEGER NOT NULL,
  t_s             REAL NOT NULL,
  displacement_mm REAL NOT NULL,
  force_n         REAL NOT NULL,
  phase           TEXT NOT NULL,
  PRIMARY KEY (run_id, idx)
) WITHOUT ROWID;
)SQL";

// v3: who asked, as the kernel says (the process's uid, or a control client's peer uid);
// the operator column stays what the client typed. NULL uid: a row from before v3.
constexpr std::string_view kV3 = R"SQL(
ALTER TABLE trials ADD COLUMN caller_uid INTEGER;
ALTER TABLE trials ADD COLUMN caller_user TEXT NOT NULL DEFAULT '';
ALTER TABLE audit_log ADD COLUMN caller_uid INTEGER;
ALTER TABLE audit_log ADD COLUMN caller_user TEXT NOT NULL DEFAULT '';
)SQL";

// v4: records corrected the way labs correct them, without rewriting what a trial used.
// A specimen no trial uses may be changed in place; one a trial uses is never changed
// again (trigger): a correction is a new row naming the row it supersedes. A trial leaves
// the statistics by an appended decision (the latest row per trial, by id, decides),
// never by an UPDATE of trials, so the raw data and the history of decisions stay.
constexpr std::string_view kV4 = R"SQL(
ALTER TABLE specimens ADD COLUMN supersedes_id INTEGER REFERENCES specimens(id);
CREATE INDEX specimens_by_supersedes ON specimens(supersedes_id);
CREATE INDEX trials_by_specimen ON trials(specimen_id);
CREATE TRIGGER specimens_used_immutable BEFORE UPDATE ON specimens
WHEN EXISTS (SELECT 1 FROM trials WHERE specimen_id = OLD.id)
BEGIN SELECT RAISE(ABORT, 'a specimen a trial uses is immutable: add a new version'); END;

CREATE TABLE trial_exclusions (
  id          INTEGER PRIMARY KEY,
  trial_id    INTEGER NOT NULL REFERENCES trials(id),
  excluded    INTEGER NOT NULL CHECK (excluded IN (0, 1)),
  reason      TEXT NOT NULL DEFAULT '',
  wall_ns     INTEGER NOT NULL,
  at          TEXT NOT NULL,
  operator    TEXT NOT NULL DEFAULT '',
  caller_uid  INTEGER,
  caller_user TEXT NOT NULL DEFAULT ''
);
CREATE INDEX trial_exclusions_by_trial ON trial_exclusions(trial_id, id);
CREATE TRIGGER trial_exclusions_no_update BEFORE UPDATE ON trial_exclusions
BEGIN SELECT RAISE(ABORT, 'exclusions are append-only: add a row'); END;
CREATE TRIGGER trial_exclusions_no_delete BEFORE DELETE ON trial_exclusions
BEGIN SELECT RAISE(ABORT, 'exclusions are append-only: add a row'); END;
-- The decision in force per trial (its latest row), for readers with the stock sqlite3.
CREATE VIEW trial_exclusion_state AS
SELECT x.* FROM trial_exclusions x
WHERE x.id = (SELECT MAX(id) FROM trial_exclusions y WHERE y.trial_id = x.trial_id);
)SQL";

}  // namespace

const std::vector<std::string_view>& migrations() {
  static const std::vector<std::string_view> m = {kV1, kV2, kV3, kV4};
  return m;
}

}  // namespace rig::db::detail
