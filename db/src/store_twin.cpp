// Store, the twin's tables (schema v2): reference series, simulation runs, calibrations.
#include <SQLiteCpp/Transaction.h>

#include <nlohmann/json.hpp>

#include "rig/common/build_info.hpp"
#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

namespace {
bool same(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || *a == *b);
}

ReferenceSeries read_reference(SQLite::Statement& q) {
  ReferenceSeries r;
  r.id = q.getColumn(0).getInt64();
  r.kind = q.getColumn(1).getString();
  r.source = q.getColumn(2).getString();
  r.texture = q.getColumn(3).getString();
  r.water_content_pct = q.getColumn(4).getDouble();
  r.penetration_speed_mm_min = q.getColumn(5).getDouble();
  r.extraction_speed_mm_min = q.getColumn(6).getDouble();
  r.compressive_n = q.getColumn(7).getDouble();
  r.compressive_sd_n = detail::opt_double(q.getColumn(8));
  r.adhesive_n = q.getColumn(9).getDouble();
  r.adhesive_sd_n = detail::opt_double(q.getColumn(10));
  if (!q.getColumn(11).isNull()) r.n = q.getColumn(11).getInt();
  r.imported_at = q.getColumn(12).getString();
  return r;
}
constexpr const char* kRefCols =
    "id, kind, source, texture, water_content_pct, penetration_speed_mm_min, extraction_speed_mm_min, "
    "compressive_n, compressive_sd_n, adhesive_n, adhesive_sd_n, n, imported_at";
}  // namespace

Id Store::add_reference_series(const ReferenceSeries& r) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  const Id id = add_reference_series_in_tx(r);
  tx.commit();
  return id;
}

std::vector<Id> Store::add_reference_series(const std::vector<ReferenceSeries>& batch) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  std::vector<Id> ids;
  ids.reserve(batch.size());
  for (const auto& r : batch) ids.push_back(add_reference_series_in_tx(r));
  tx.commit();
  return ids;
}

Id Store::add_reference_series_in_tx(const ReferenceSeries& r) {
  if (r.source.empty()) throw StoreError("reference series: source must name where the values come from");
  if (r.texture.empty()) throw StoreError("reference series: texture must not be empty");
  {
    SQLite::Statement q(sql(), std::string("SELECT ") + kRefCols +
                                   " FROM reference_series WHERE source = :source AND texture = :texture AND "
                                   "water_content_pct = :w AND penetration_speed_mm_min = :v");
    q.bind(":source", r.source);
    q.bind(":texture", r.texture);
    q.bind(":w", r.water_content_pct);
    q.bind(":v", r.penetration_speed_mm_min);
    if (q.executeStep()) {
      const ReferenceSeries old = read_reference(q);
      if (old.extraction_speed_mm_min != r.extraction_speed_mm_min || old.compressive_n != r.compressive_n ||
          old.adhesive_n != r.adhesive_n || !same(old.compressive_sd_n, r.compressive_sd_n) ||
          !same(old.adhesive_sd_n, r.adhesive_sd_n) || old.n != r.n)
        throw StoreError("reference series '" + r.source + "' " + r.texture + " " +
                         std::to_string(r.water_content_pct) +
                         " % is already stored with different values: reference data is immutable");
      return old.id;
    }
  }
  const auto now = detail::stamp();
  SQLite::Statement ins(sql(),
                        "INSERT INTO reference_series (kind, source, texture, water_content_pct, "
                        "penetration_speed_mm_min, extraction_speed_mm_min, compressive_n, compressive_sd_n, "
                        "adhesive_n, adhesive_sd_n, n, imported_wall_ns, imported_at) VALUES ('reference', "
                        ":source, :texture, :w, :vp, :ve, :c, :c_sd, :a, :a_sd, :n, :ns, :at)");
  ins.bind(":source", r.source);
  ins.bind(":texture", r.texture);
  ins.bind(":w", r.water_content_pct);
  ins.bind(":vp", r.penetration_speed_mm_min);
  ins.bind(":ve", r.extraction_speed_mm_min);
  ins.bind(":c", r.compressive_n);
  detail::bind_opt(ins, ":c_sd", r.compressive_sd_n);
  ins.bind(":a", r.adhesive_n);
  detail::bind_opt(ins, ":a_sd", r.adhesive_sd_n);
  detail::bind_opt(ins, ":n", r.n);
  ins.bind(":ns", now.wall_ns);
  ins.bind(":at", now.iso);
  ins.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"reference_series_id", id}, {"source", r.source}, {"texture", r.texture},
                      {"water_content_pct", r.water_content_pct}};
  audit_in_tx("reference.added", d.dump(), std::nullopt);
  return id;
}

std::vector<ReferenceSeries> Store::list_reference_series(std::string_view source) {
  SQLite::Statement q(sql(), std::string("SELECT ") + kRefCols +
                                 " FROM reference_series WHERE (:source = '' OR source = :source) "
                                 "ORDER BY source, texture, water_content_pct, penetration_speed_mm_min");
  q.bind(":source", std::string(source));
  std::vector<ReferenceSeries> out;
  while (q.executeStep()) out.push_back(read_reference(q));
  return out;
}

// ---- simulation runs ----

namespace {
// One run and its curve, inside the caller's write transaction.
Id insert_simulation_run(SQLite::Database& db, const SimulationRun& r) {
  detail::require_json_object(r.parameters_json, "simulation parameters");
  const auto now = detail::stamp();
  SQLite::Statement q(db,
                      "INSERT INTO simulation_runs (trial_id, calibration_id, purpose, texture, water_content_pct, "
                      "method_id, parameters, seed, build_id, wall_s, compressive_n, adhesive_n, created_wall_ns, "
                      "created_at) VALUES (:trial, :cal, :purpose, :texture, :w, :method, :params, :seed, :build, "
                      ":wall_s, :c, :a, :ns, :at)");
  detail::bind_opt(q, ":trial", r.trial_id);
  detail::bind_opt(q, ":cal", r.calibration_id);
  q.bind(":purpose", r.purpose);
  q.bind(":texture", r.texture);
  q.bind(":w", r.water_content_pct);
  q.bind(":method", r.method_id);
  q.bind(":params", r.parameters_json);
  // SQLite integers are signed 64-bit: the seed's bits are stored as such.
  q.bind(":seed", static_cast<std::int64_t>(r.seed));
  q.bind(":build", r.build_id.empty() ? std::string(common::build_id()) : r.build_id);
  q.bind(":wall_s", r.wall_s);
  q.bind(":c", r.compressive_n);
  q.bind(":a", r.adhesive_n);
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.exec();
  const Id id = db.getLastInsertRowid();
  SQLite::Statement p(db, "INSERT INTO sim_curve_points (run_id, idx, t_s, displacement_mm, force_n, phase) "
                          "VALUES (:run, :idx, :t, :d, :f, :phase)");
  std::int64_t idx = 0;
  for (const auto& s : r.curve) {
    p.bind(":run", id);
    p.bind(":idx", idx++);
    p.bind(":t", s.t_s);
    p.bind(":d", s.displacement_mm);
    p.bind(":f", s.force_n);
    p.bind(":phase", std::string(common::to_string(s.phase)));
    p.exec();
    p.reset();
  }
  return id;
}

std::vector<Id> insert_simulation_runs(SQLite::Database& db, const std::vector<SimulationRun>& runs) {
  std::vector<Id> ids;
  ids.reserve(runs.size());
  for (const auto& r : runs) ids.push_back(insert_simulation_run(db, r));
  return ids;
}
}  // namespace

Id Store::add_simulation_run(const SimulationRun& r) { return add_simulation_runs({r}).front(); }

std::vector<Id> Store::add_simulation_runs(const std::vector<SimulationRun>& runs) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  const auto ids = insert_simulation_runs(sql(), runs);
  tx.commit();
  return ids;
}

namespace {
constexpr const char* kRunCols =
    "id, trial_id, calibration_id, purpose, texture, water_content_pct, method_id, parameters, seed, build_id, "
    "wall_s, compressive_n, adhesive_n, created_at";

SimulationRun read_run(SQLite::Statement& q) {
  SimulationRun r;
  r.id = q.getColumn(0).getInt64();
  r.trial_id = detail::opt_int64(q.getColumn(1));
  r.calibration_id = detail::opt_int64(q.getColumn(2));
  r.purpose = q.getColumn(3).getString();
  r.texture = q.getColumn(4).getString();
  r.water_content_pct = q.getColumn(5).getDouble();
  r.method_id = q.getColumn(6).getInt64();
  r.parameters_json = q.getColumn(7).getString();
  r.seed = static_cast<std::uint64_t>(q.getColumn(8).getInt64());
  r.build_id = q.getColumn(9).getString();
  r.wall_s = q.getColumn(10).getDouble();
  r.compressive_n = q.getColumn(11).getDouble();
  r.adhesive_n = q.getColumn(12).getDouble();
  r.created_at = q.getColumn(13).getString();
  return r;
}

void load_curve(SQLite::Database& db, SimulationRun& r) {
  SQLite::Statement q(db, "SELECT t_s, displacement_mm, force_n, phase FROM sim_curve_points WHERE run_id = :run "
                          "ORDER BY idx");
  q.bind(":run", r.id);
  while (q.executeStep()) {
    common::CurveSample s;
    s.t_s = q.getColumn(0).getDouble();
    s.displacement_mm = q.getColumn(1).getDouble();
    s.force_n = q.getColumn(2).getDouble();
    s.phase = common::phase_from_string(q.getColumn(3).getString()).value_or(common::Phase::idle);
    r.curve.push_back(s);
  }
}
}  // namespace

std::optional<SimulationRun> Store::simulation_run(Id id, bool with_curve) {
  SQLite::Statement q(sql(), std::string("SELECT ") + kRunCols + " FROM simulation_runs WHERE id = :id");
  q.bind(":id", id);
  if (!q.executeStep()) return std::nullopt;
  SimulationRun r = read_run(q);
  if (with_curve) load_curve(sql(), r);
  return r;
}

std::vector<SimulationRun> Store::list_simulation_runs(std::optional<Id> trial, bool with_curve) {
  SQLite::Statement q(sql(), std::string("SELECT ") + kRunCols +
                                 " FROM simulation_runs WHERE (:trial IS NULL OR trial_id = :trial) ORDER BY id");
  detail::bind_opt(q, ":trial", trial);
  std::vector<SimulationRun> out;
  while (q.executeStep()) out.push_back(read_run(q));
  if (with_curve)
    for (auto& r : out) load_curve(sql(), r);
  return out;
}

// ---- calibrations ----

Id Store::add_calibration(std::string_view name, std::string_view payload_json) {
  const std::string payload(payload_json);
  return add_calibration(name, {}, [&](const std::vector<Id>&) { return payload; });
}

Id Store::add_calibration(std::string_view name, const std::vector<SimulationRun>& runs,
                          const std::function<std::string(const std::vector<Id>&)>& payload_for) {
  if (name.empty()) throw StoreError("calibration name must not be empty");
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  if (calibration(name))
    throw StoreError("calibration '" + std::string(name) + "' already exists: calibrations are immutable, "
                     "store the new one under another name");
  const std::string payload_json = payload_for(insert_simulation_runs(sql(), runs));
  detail::require_json_object(payload_json, "calibration payload");
  const auto now = detail::stamp();
  SQLite::Statement q(sql(), "INSERT INTO calibrations (name, created_wall_ns, created_at, payload) "
                             "VALUES (:name, :ns, :at, :payload)");
  q.bind(":name", std::string(name));
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.bind(":payload", payload_json);
  q.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"calibration_id", id}, {"name", std::string(name)}};
  audit_in_tx("calibration.added", d.dump(), std::nullopt);
  tx.commit();
  return id;
}

namespace {
constexpr const char* kCalSelect =
    "SELECT c.id, c.name, c.created_at, c.payload, (a.calibration_id IS NOT NULL) FROM calibrations c "
    "LEFT JOIN active_calibration a ON a.calibration_id = c.id ";
CalibrationRecord read_cal(SQLite::Statement& q) {
  CalibrationRecord c;
  c.id = q.getColumn(0).getInt64();
  c.name = q.getColumn(1).getString();
  c.created_at = q.getColumn(2).getString();
  c.payload_json = q.getColumn(3).getString();
  c.active = q.getColumn(4).getInt() != 0;
  return c;
}
}  // namespace

std::optional<CalibrationRecord> Store::calibration(std::string_view name) {
  SQLite::Statement q(sql(), std::string(kCalSelect) + "WHERE c.name = :name");
  q.bind(":name", std::string(name));
  if (!q.executeStep()) return std::nullopt;
  return read_cal(q);
}

std::vector<CalibrationRecord> Store::list_calibrations() {
  SQLite::Statement q(sql(), std::string(kCalSelect) + "ORDER BY c.id");
  std::vector<CalibrationRecord> out;
  while (q.executeStep()) out.push_back(read_cal(q));
  return out;
}

void Store::set_active_calibration(std::string_view name) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  auto c = calibration(name);
  if (!c) throw StoreError("no calibration named '" + std::string(name) + "'");
  SQLite::Statement q(sql(), "INSERT OR REPLACE INTO active_calibration (slot, calibration_id, set_wall_ns) "
                             "VALUES (1, :id, :ns)");
  q.bind(":id", c->id);
  q.bind(":ns", detail::stamp().wall_ns);
  q.exec();
  nlohmann::json d = {{"calibration_id", c->id}, {"name", c->name}};
  audit_in_tx("calibration.activated", d.dump(), std::nullopt);
  tx.commit();
}

std::optional<CalibrationRecord> Store::active_calibration() {
  SQLite::Statement q(sql(), std::string(kCalSelect) + "WHERE a.calibration_id IS NOT NULL");
  if (!q.executeStep()) return std::nullopt;
  return read_cal(q);
}

}  // namespace rig::db
