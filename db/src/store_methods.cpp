// Store: custom methods, numbered by version (rig method add|copy). The methods table's
// triggers refuse UPDATE and DELETE, so a version a trial used never changes.
#include <SQLiteCpp/Transaction.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/common/units.hpp"
#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

Store::MethodAdded Store::add_method_version(const common::TestMethod& wanted) {
  if (common::find_builtin_method(wanted.name))
    throw StoreError("method '" + wanted.name + "' is built in and cannot be redefined: give yours another name "
                     "(rig method copy " + wanted.name + " NEW --set key=value)");
  common::TestMethod m = wanted;
  m.version = 1;
  try {
    common::validate(m);
  } catch (const std::invalid_argument& e) {
    throw StoreError(e.what());
  }
  // validate() reads records up to the indicator's overload (older ones may hold more); a
  // new method must stay under the load cell's limit, which rigd applies over it anyway.
  if (m.force_limit_n > common::kLoadCellSafeLimit_n) {
    char why[300];
    std::snprintf(why, sizeof why,
                  "method field 'force_limit_n': %.1f N is above the load cell's limit of %.1f N (90 %% of the "
                  "981 N capacity, paper Table 2; rigd's [safety] force_limit_n applies over any method's)",
                  m.force_limit_n, common::kLoadCellSafeLimit_n);
    throw StoreError(why);
  }
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  const auto latest = find_method(m.name);
  if (latest && common::same_content(latest->method, m)) return {*latest, false};
  if (latest) m.version = latest->method.version + 1;
  const auto now = detail::stamp();
  SQLite::Statement ins(sql(), "INSERT INTO methods (name, version, json, created_wall_ns, created_at) "
                               "VALUES (:name, :version, :json, :ns, :at)");
  ins.bind(":name", m.name);
  ins.bind(":version", m.version);
  ins.bind(":json", common::to_json(m));
  ins.bind(":ns", now.wall_ns);
  ins.bind(":at", now.iso);
  ins.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"method_id", id}, {"name", m.name}, {"version", m.version}};
  if (latest) d["previous_version"] = latest->method.version;
  audit_in_tx("method.added", d.dump(), std::nullopt);
  tx.commit();
  return {*method(id), true};
}

std::int64_t Store::trial_count_of_method(Id method) {
  SQLite::Statement q(sql(), "SELECT COUNT(*) FROM trials WHERE method_id = :id");
  q.bind(":id", method);
  q.executeStep();
  return q.getColumn(0).getInt64();
}

}  // namespace rig::db
