#pragma once
// Prepared inserts into the raw sample tables, shared by Store::append_* and SampleWriter.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include <cstdint>

#include "rig/common/samples.hpp"
#include "rig/db/records.hpp"

namespace rig::db::detail {

enum class RawTable { force, position, phase };
// The next seq for a trial in a raw table (seq is contiguous from 0: MAX(seq) + 1).
std::int64_t next_seq(SQLite::Database& db, RawTable table, Id trial);

class SampleInserter {
 public:
  explicit SampleInserter(SQLite::Database& db);
  void force(Id trial, std::int64_t seq, const common::ForceSample& s);
  void position(Id trial, std::int64_t seq, const common::PositionSample& s);
  void phase(Id trial, std::int64_t seq, const common::PhaseEvent& e);
  // Back to the start with no bindings (after an insert threw before its own reset).
  void reset();

 private:
  SQLite::Statement force_, position_, phase_;
};

}  // namespace rig::db::detail
