// Store: excluding a trial from the statistics and including it again. Each decision is
// an appended row of trial_exclusions (schema v4); the latest row per trial decides. The
// trial, its samples and its results are never changed.
#include <SQLiteCpp/Transaction.h>

#include <nlohmann/json.hpp>

#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

namespace detail {

ExclusionRecord read_exclusion(SQLite::Statement& q, int first) {
  ExclusionRecord x;
  x.id = q.getColumn(first).getInt64();
  x.trial_id = q.getColumn(first + 1).getInt64();
  x.excluded = q.getColumn(first + 2).getInt() != 0;
  x.reason = text(q.getColumn(first + 3));
  x.wall_ns = q.getColumn(first + 4).getInt64();
  x.at = text(q.getColumn(first + 5));
  x.operator_name = text(q.getColumn(first + 6));
  x.caller = {opt_int64(q.getColumn(first + 7)).value_or(-1), text(q.getColumn(first + 8))};
  return x;
}

}  // namespace detail

namespace {

constexpr const char* kExclusionCols = "id, trial_id, excluded, reason, wall_ns, at, operator, caller_uid, caller_user";

std::optional<ExclusionRecord> latest(SQLite::Database& db, Id trial) {
  SQLite::Statement q(db, std::string("SELECT ") + kExclusionCols +
                              " FROM trial_exclusions WHERE trial_id = :id ORDER BY id DESC LIMIT 1");
  q.bind(":id", trial);
  if (!q.executeStep()) return std::nullopt;
  return detail::read_exclusion(q, 0);
}

std::string trial_status(SQLite::Database& db, Id trial) {
  SQLite::Statement q(db, "SELECT status FROM trials WHERE id = :id");
  q.bind(":id", trial);
  if (!q.executeStep()) throw StoreError("no trial " + std::to_string(trial));
  return q.getColumn(0).getString();
}

ExclusionRecord append(SQLite::Database& db, const std::string& operator_name, const Caller& caller, Id trial,
                       bool excluded, std::string_view reason) {
  const auto now = detail::stamp();
  SQLite::Statement q(db, "INSERT INTO trial_exclusions (trial_id, excluded, reason, wall_ns, at, operator, caller_uid, "
                          "caller_user) VALUES (:trial, :excluded, :reason, :ns, :at, :operator, :uid, :user)");
  q.bind(":trial", trial);
  q.bind(":excluded", excluded ? 1 : 0);
  q.bind(":reason", std::string(reason));
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.bind(":operator", operator_name);
  detail::bind_opt(q, ":uid", caller.uid >= 0 ? std::optional<std::int64_t>(caller.uid) : std::nullopt);
  q.bind(":user", caller.user);
  q.exec();
  ExclusionRecord x{db.getLastInsertRowid(), trial, excluded, std::string(reason), now.wall_ns, now.iso,
                    operator_name, caller};
  nlohmann::json d = {{"trial_id", trial}, {"exclusion_id", x.id}, {"reason", x.reason}};
  detail::insert_audit(db, operator_name, caller, excluded ? "trial.excluded" : "trial.included", d.dump(), trial);
  return x;
}

std::string describe(const ExclusionRecord& x) {
  return "excluded: " + x.reason + ", by " + x.caller.user + ", " + x.at;
}

bool blank(std::string_view s) { return s.find_first_not_of(" \t\r\n") == std::string_view::npos; }

}  // namespace

ExclusionRecord Store::exclude_trial(Id trial, std::string_view reason) {
  if (blank(reason)) throw StoreError("trial " + std::to_string(trial) + ": an exclusion needs a reason");
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  if (trial_status(sql(), trial) == "running")
    throw StoreError("trial " + std::to_string(trial) + " is running: exclude it once it has ended");
  if (auto cur = latest(sql(), trial); cur && cur->excluded)
    throw StoreError("trial " + std::to_string(trial) + " is already " + describe(*cur));
  auto x = append(sql(), operator_, caller_, trial, true, reason);
  tx.commit();
  return x;
}

ExclusionRecord Store::include_trial(Id trial, std::string_view reason) {
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  trial_status(sql(), trial);  // throws for an unknown trial
  const auto cur = latest(sql(), trial);
  if (!cur || !cur->excluded) throw StoreError("trial " + std::to_string(trial) + " is not excluded");
  auto x = append(sql(), operator_, caller_, trial, false, reason);
  tx.commit();
  return x;
}

std::vector<ExclusionRecord> Store::exclusion_history(Id trial) {
  SQLite::Statement q(sql(), std::string("SELECT ") + kExclusionCols +
                                 " FROM trial_exclusions WHERE trial_id = :id ORDER BY id");
  q.bind(":id", trial);
  std::vector<ExclusionRecord> out;
  while (q.executeStep()) out.push_back(detail::read_exclusion(q, 0));
  return out;
}

}  // namespace rig::db
