#pragma once
// Small helpers shared by the Store's source files.
#include <SQLiteCpp/Column.h>
#include <SQLiteCpp/Statement.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "rig/common/time.hpp"

namespace rig::db::detail {

struct Stamp {
  std::int64_t wall_ns;
  std::string iso;
};
inline Stamp stamp(std::int64_t wall_ns = 0) {
  if (wall_ns == 0) wall_ns = common::unix_ns_now();
  return {wall_ns, common::iso8601_utc_from_ns(wall_ns)};
}

template <class T>
void bind_opt(SQLite::Statement& q, const char* name, const std::optional<T>& v) {
  if (v) q.bind(name, *v);
  else q.bind(name);
}
inline std::optional<double> opt_double(const SQLite::Column& c) {
  if (c.isNull()) return std::nullopt;
  return c.getDouble();
}
inline std::optional<std::int64_t> opt_int64(const SQLite::Column& c) {
  if (c.isNull()) return std::nullopt;
  return c.getInt64();
}
inline std::string text(const SQLite::Column& c) { return c.isNull() ? std::string() : c.getString(); }

// Throws StoreError if s is not a JSON object (what names the field).
void require_json_object(std::string_view s, std::string_view what);

}  // namespace rig::db::detail

#include <SQLiteCpp/Database.h>

#include "rig/db/records.hpp"

namespace rig::db::detail {

// Shared by Store and SampleWriter (which has its own connection). None of these opens a
// transaction: the caller does.
void insert_audit(SQLite::Database& db, const std::string& operator_name, const Caller& caller,
                  std::string_view action, std::string_view details_json, std::optional<Id> trial);
void set_contact(SQLite::Database& db, Id trial, double contact_travel_mm, std::int64_t t0_mono_ns);
// An exclusion row read from columns first.. of q (id, trial_id, excluded, reason, wall_ns,
// at, operator, caller_uid, caller_user).
ExclusionRecord read_exclusion(SQLite::Statement& q, int first);
// running -> completed | aborted; throws StoreError if the trial is unknown or not running.
void finish_trial(SQLite::Database& db, const std::string& operator_name, const Caller& caller, Id trial,
                  TrialStatus status, std::string_view reason, std::int64_t ended_wall_ns);

}  // namespace rig::db::detail
