// Store: the trial lifecycle (running -> completed | aborted, never back).
#include <SQLiteCpp/Transaction.h>

#include <nlohmann/json.hpp>

#include "rig/common/build_info.hpp"
#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

std::string_view to_string(TrialStatus s) {
  switch (s) {
    case TrialStatus::running: return "running";
    case TrialStatus::completed: return "completed";
    case TrialStatus::aborted: return "aborted";
  }
  return "running";
}

std::optional<TrialStatus> trial_status_from_string(std::string_view s) {
  if (s == "running") return TrialStatus::running;
  if (s == "completed") return TrialStatus::completed;
  if (s == "aborted") return TrialStatus::aborted;
  return std::nullopt;
}

namespace detail {

void set_contact(SQLite::Database& db, Id trial, double contact_travel_mm, std::int64_t t0_mono_ns) {
  SQLite::Statement q(db, "UPDATE trials SET contact_travel_mm = :travel, t0_mono_ns = :t0 WHERE id = :id");
  q.bind(":travel", contact_travel_mm);
  q.bind(":t0", t0_mono_ns);
  q.bind(":id", trial);
  if (q.exec() != 1) throw StoreError("no trial " + std::to_string(trial));
}

void finish_trial(SQLite::Database& db, const std::string& operator_name, const Caller& caller, Id trial,
                  TrialStatus status, std::string_view reason, std::int64_t ended_wall_ns) {
  if (status == TrialStatus::running) throw StoreError("finish_trial: status must be completed or aborted");
  {
    SQLite::Statement q(db, "SELECT status FROM trials WHERE id = :id");
    q.bind(":id", trial);
    if (!q.executeStep()) throw StoreError("no trial " + std::to_string(trial));
    const std::string cur = q.getColumn(0).getString();
    if (cur != "running")
      throw StoreError("trial " + std::to_string(trial) + " is already " + cur + ", not running");
  }
  const auto end = stamp(ended_wall_ns);
  SQLite::Statement u(db, "UPDATE trials SET status = :status, abort_reason = :reason, ended_wall_ns = :ns, "
                          "ended_at = :at WHERE id = :id AND status = 'running'");
  u.bind(":status", std::string(to_string(status)));
  if (status == TrialStatus::aborted) u.bind(":reason", std::string(reason));
  else u.bind(":reason");
  u.bind(":ns", end.wall_ns);
  u.bind(":at", end.iso);
  u.bind(":id", trial);
  u.exec();
  nlohmann::json d = {{"trial_id", trial}};
  if (status == TrialStatus::aborted) d["reason"] = std::string(reason);
  insert_audit(db, operator_name, caller, status == TrialStatus::aborted ? "trial.aborted" : "trial.completed",
               d.dump(), trial);
}

}  // namespace detail

void Store::require_trial(Id trial) {
  SQLite::Statement q(sql(), "SELECT 1 FROM trials WHERE id = :id");
  q.bind(":id", trial);
  if (!q.executeStep()) throw StoreError("no trial " + std::to_string(trial));
}

Id Store::begin_trial(const TrialStart& t) {
  detail::require_json_object(t.instrument_settings_json, "instrument settings");
  const auto start = detail::stamp(t.started_wall_ns);
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  if (!specimen(t.specimen_id)) throw StoreError("no specimen " + std::to_string(t.specimen_id));
  if (!method(t.method_id)) throw StoreError("no method " + std::to_string(t.method_id));
  const std::string op = t.operator_name.empty() ? operator_ : t.operator_name;
  const Caller& caller = t.caller ? *t.caller : caller_;
  SQLite::Statement q(sql(),
                      "INSERT INTO trials (specimen_id, method_id, status, started_wall_ns, started_at, "
                      "operator, os_user, caller_uid, caller_user, instrument_settings, build_id) VALUES (:specimen, "
                      ":method, 'running', :ns, :at, :operator, :os_user, :uid, :user, :settings, :build)");
  detail::bind_opt(q, ":uid", caller.uid >= 0 ? std::optional<std::int64_t>(caller.uid) : std::nullopt);
  q.bind(":user", caller.user);
  q.bind(":specimen", t.specimen_id);
  q.bind(":method", t.method_id);
  q.bind(":ns", start.wall_ns);
  q.bind(":at", start.iso);
  q.bind(":operator", op);
  q.bind(":os_user", os_user_name());
  q.bind(":settings", t.instrument_settings_json);
  q.bind(":build", t.build_id.empty() ? std::string(common::build_id()) : t.build_id);
  q.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"trial_id", id}, {"specimen_id", t.specimen_id}, {"method_id", t.method_id}};
  detail::insert_audit(sql(), op, caller, "trial.started", d.dump(), id);
  tx.commit();
  return id;
}

void Store::set_contact(Id trial, double contact_travel_mm, std::int64_t t0_mono_ns) {
  detail::set_contact(sql(), trial, contact_travel_mm, t0_mono_ns);
}

void Store::complete_trial(Id trial, std::int64_t ended_wall_ns) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  detail::finish_trial(sql(), operator_, caller_, trial, TrialStatus::completed, {}, ended_wall_ns);
  tx.commit();
}

void Store::abort_trial(Id trial, std::string_view reason, std::int64_t ended_wall_ns) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  detail::finish_trial(sql(), operator_, caller_, trial, TrialStatus::aborted, reason, ended_wall_ns);
  tx.commit();
}

int Store::abort_running_trials(std::string_view reason) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  std::vector<Id> ids;
  {
    SQLite::Statement q(sql(), "SELECT id FROM trials WHERE status = 'running' ORDER BY id");
    while (q.executeStep()) ids.push_back(q.getColumn(0).getInt64());
  }
  // A trial left running by a killed daemon ended when its last sample was taken, not when
  // rigd came back: its end is the newest force or position sample's wall time (its start
  // if it has none).
  SQLite::Statement last(sql(),
                         "SELECT MAX(t.started_wall_ns, COALESCE((SELECT MAX(wall_ns) FROM force_samples WHERE "
                         "trial_id = t.id), 0), COALESCE((SELECT MAX(wall_ns) FROM position_samples WHERE trial_id "
                         "= t.id), 0)) FROM trials t WHERE t.id = :id");
  for (Id id : ids) {
    last.reset();
    last.bind(":id", id);
    last.executeStep();
    const std::int64_t ended_wall_ns = last.getColumn(0).getInt64();
    detail::finish_trial(sql(), operator_, caller_, id, TrialStatus::aborted, reason, ended_wall_ns);
  }
  tx.commit();
  return static_cast<int>(ids.size());
}

namespace {
constexpr const char* kTrialSelect =
    "SELECT t.id, t.specimen_id, t.method_id, s.label, s.texture, s.water_content_pct, m.name, m.version, "
    "t.status, t.abort_reason, t.started_wall_ns, t.ended_wall_ns, t.started_at, t.ended_at, t.operator, "
    "t.os_user, t.instrument_settings, t.build_id, t.contact_travel_mm, t.t0_mono_ns, "
    "(SELECT COALESCE(MAX(seq) + 1, 0) FROM force_samples f WHERE f.trial_id = t.id), "
    "(SELECT COALESCE(MAX(seq) + 1, 0) FROM position_samples p WHERE p.trial_id = t.id), "
    "(SELECT COALESCE(MAX(seq) + 1, 0) FROM phase_events e WHERE e.trial_id = t.id), t.caller_uid, t.caller_user, "
    "x.id, x.trial_id, x.excluded, x.reason, x.wall_ns, x.at, x.operator, x.caller_uid, x.caller_user "
    "FROM trials t JOIN specimens s ON s.id = t.specimen_id JOIN methods m ON m.id = t.method_id "
    // The exclusion decision in force: the trial's latest row of trial_exclusions.
    "LEFT JOIN trial_exclusions x ON x.id = (SELECT MAX(y.id) FROM trial_exclusions y WHERE y.trial_id = t.id) ";

TrialRecord read_trial(SQLite::Statement& q) {
  TrialRecord r;
  r.id = q.getColumn(0).getInt64();
  r.specimen_id = q.getColumn(1).getInt64();
  r.method_id = q.getColumn(2).getInt64();
  r.specimen_label = q.getColumn(3).getString();
  r.texture = q.getColumn(4).getString();
  r.water_content_pct = q.getColumn(5).getDouble();
  r.method_name = q.getColumn(6).getString();
  r.method_version = q.getColumn(7).getInt();
  r.status = trial_status_from_string(q.getColumn(8).getString()).value_or(TrialStatus::running);
  r.abort_reason = detail::text(q.getColumn(9));
  r.started_wall_ns = q.getColumn(10).getInt64();
  r.ended_wall_ns = detail::opt_int64(q.getColumn(11));
  r.started_at = q.getColumn(12).getString();
  r.ended_at = detail::text(q.getColumn(13));
  r.operator_name = q.getColumn(14).getString();
  r.os_user = q.getColumn(15).getString();
  r.instrument_settings_json = q.getColumn(16).getString();
  r.build_id = q.getColumn(17).getString();
  r.contact_travel_mm = detail::opt_double(q.getColumn(18));
  r.t0_mono_ns = detail::opt_int64(q.getColumn(19));
  r.n_force = q.getColumn(20).getInt64();
  r.n_position = q.getColumn(21).getInt64();
  r.n_phase = q.getColumn(22).getInt64();
  r.caller = {detail::opt_int64(q.getColumn(23)).value_or(-1), detail::text(q.getColumn(24))};
  if (!q.getColumn(25).isNull() && q.getColumn(27).getInt() != 0) r.exclusion = detail::read_exclusion(q, 25);
  return r;
}
}  // namespace

std::optional<TrialRecord> Store::trial(Id id) {
  SQLite::Statement q(sql(), std::string(kTrialSelect) + "WHERE t.id = :id");
  q.bind(":id", id);
  if (!q.executeStep()) return std::nullopt;
  return read_trial(q);
}

std::vector<TrialRecord> Store::list_trials() {
  SQLite::Statement q(sql(), std::string(kTrialSelect) + "ORDER BY t.id");
  std::vector<TrialRecord> out;
  while (q.executeStep()) out.push_back(read_trial(q));
  return out;
}

}  // namespace rig::db
