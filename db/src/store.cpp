// Store: construction, OS user, audit log, JSON checks.
#include "rig/db/store.hpp"

#include <SQLiteCpp/Transaction.h>
#include <pwd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <vector>
#include <nlohmann/json.hpp>

#include "store_util.hpp"

namespace rig::db {

namespace detail {
void require_json_object(std::string_view s, std::string_view what) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(s);
  } catch (const nlohmann::json::parse_error& e) {
    throw StoreError(std::string(what) + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw StoreError(std::string(what) + ": must be a JSON object");
}
}  // namespace detail

std::string os_user_name() {
  if (const char* u = std::getenv("USER"); u && *u) return u;
  if (const passwd* pw = getpwuid(geteuid())) return pw->pw_name;
  return "uid" + std::to_string(geteuid());
}

Caller caller_of_uid(std::int64_t uid) {
  Caller c{uid, {}};
  passwd pw{}, *found = nullptr;
  std::vector<char> buf(16384);
  if (uid >= 0 && getpwuid_r(static_cast<uid_t>(uid), &pw, buf.data(), buf.size(), &found) == 0 && found)
    c.user = found->pw_name;
  else
    c.user = "uid " + std::to_string(uid);
  return c;
}

// An admin action run as rigd's user through sudo (README "Who may write the database":
// `sudo -u soilrig rig ...`) is recorded as the user who ran sudo: sudo sets SUDO_UID to
// that user's uid. Only someone already allowed to act as this uid could set it otherwise,
// and that one can write the database anyway; the os_user column still names the uid that
// wrote.
Caller this_process_caller() {
  const auto euid = static_cast<std::int64_t>(geteuid());
  if (const char* s = std::getenv("SUDO_UID"); s && *s) {
    char* end = nullptr;
    errno = 0;
    const long long uid = std::strtoll(s, &end, 10);
    if (errno == 0 && end && *end == '\0' && uid >= 0 && uid != euid) return caller_of_uid(uid);
  }
  return caller_of_uid(euid);
}

Store::Store(Database db) : db_(std::move(db)) {}

Store Store::open(const std::string& path, OpenMode mode) { return Store(Database::open(path, mode)); }

namespace detail {
void insert_audit(SQLite::Database& db, const std::string& operator_name, const Caller& caller,
                  std::string_view action, std::string_view details_json, std::optional<Id> trial) {
  require_json_object(details_json, "audit details");
  const auto now = stamp();
  SQLite::Statement q(db,
                      "INSERT INTO audit_log (wall_ns, at, operator, os_user, caller_uid, caller_user, action, "
                      "trial_id, details) VALUES (:wall_ns, :at, :operator, :os_user, :uid, :user, :action, "
                      ":trial_id, :details)");
  bind_opt(q, ":uid", caller.uid >= 0 ? std::optional<std::int64_t>(caller.uid) : std::nullopt);
  q.bind(":user", caller.user);
  q.bind(":wall_ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.bind(":operator", operator_name);
  q.bind(":os_user", os_user_name());
  q.bind(":action", std::string(action));
  bind_opt(q, ":trial_id", trial);
  q.bind(":details", std::string(details_json));
  q.exec();
}
}  // namespace detail

void Store::audit_in_tx(std::string_view action, std::string_view details_json, std::optional<Id> trial) {
  detail::insert_audit(sql(), operator_, caller_, action, details_json, trial);
}

void Store::audit(std::string_view action, std::string_view details_json, std::optional<Id> trial) {
  audit_in_tx(action, details_json, trial);
}

std::vector<AuditEntry> Store::audit_log(std::size_t limit) {
  std::string sql_text =
      "SELECT id, wall_ns, at, operator, os_user, action, trial_id, details, caller_uid, caller_user FROM audit_log "
      "ORDER BY id";
  if (limit > 0)
    sql_text = "SELECT * FROM (SELECT id, wall_ns, at, operator, os_user, action, trial_id, details, caller_uid, "
               "caller_user FROM audit_log ORDER BY id DESC LIMIT " + std::to_string(limit) + ") ORDER BY id";
  SQLite::Statement q(sql(), sql_text);
  std::vector<AuditEntry> out;
  while (q.executeStep()) {
    AuditEntry a;
    a.id = q.getColumn(0).getInt64();
    a.wall_ns = q.getColumn(1).getInt64();
    a.at = q.getColumn(2).getString();
    a.operator_name = q.getColumn(3).getString();
    a.os_user = q.getColumn(4).getString();
    a.action = q.getColumn(5).getString();
    a.trial_id = detail::opt_int64(q.getColumn(6));
    a.details_json = q.getColumn(7).getString();
    a.caller = {detail::opt_int64(q.getColumn(8)).value_or(-1), detail::text(q.getColumn(9))};
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace rig::db
