#include "sample_sql.hpp"

#include <string>

namespace rig::db::detail {

std::int64_t next_seq(SQLite::Database& db, RawTable table, Id trial) {
  const char* sql = table == RawTable::force      ? "SELECT COALESCE(MAX(seq) + 1, 0) FROM force_samples WHERE trial_id = :t"
                    : table == RawTable::position ? "SELECT COALESCE(MAX(seq) + 1, 0) FROM position_samples WHERE trial_id = :t"
                                                  : "SELECT COALESCE(MAX(seq) + 1, 0) FROM phase_events WHERE trial_id = :t";
  SQLite::Statement q(db, sql);
  q.bind(":t", trial);
  q.executeStep();
  return q.getColumn(0).getInt64();
}

SampleInserter::SampleInserter(SQLite::Database& db)
    : force_(db, "INSERT INTO force_samples (trial_id, seq, mono_ns, wall_ns, force_n, stable, overload, net) "
                 "VALUES (:trial, :seq, :mono, :wall, :force, :stable, :overload, :net)"),
      position_(db, "INSERT INTO position_samples (trial_id, seq, mono_ns, wall_ns, travel_mm) "
                    "VALUES (:trial, :seq, :mono, :wall, :travel)"),
      phase_(db, "INSERT INTO phase_events (trial_id, seq, mono_ns, phase) VALUES (:trial, :seq, :mono, :phase)") {}

// Bound by index in the order of the named parameters above (?1..?N): this is the hot
// path of the ingest (200,000 samples/s goal), where a name lookup per bind shows up.
void SampleInserter::force(Id trial, std::int64_t seq, const common::ForceSample& s) {
  force_.bind(1, trial);
  force_.bind(2, seq);
  force_.bind(3, static_cast<std::int64_t>(s.mono_ns));
  force_.bind(4, static_cast<std::int64_t>(s.wall_ns));
  force_.bind(5, s.force_n);
  force_.bind(6, s.stable ? 1 : 0);
  force_.bind(7, s.overload ? 1 : 0);
  force_.bind(8, s.net ? 1 : 0);
  force_.exec();
  force_.reset();
}

void SampleInserter::position(Id trial, std::int64_t seq, const common::PositionSample& s) {
  position_.bind(1, trial);
  position_.bind(2, seq);
  position_.bind(3, static_cast<std::int64_t>(s.mono_ns));
  position_.bind(4, static_cast<std::int64_t>(s.wall_ns));
  position_.bind(5, s.travel_mm);
  position_.exec();
  position_.reset();
}

void SampleInserter::phase(Id trial, std::int64_t seq, const common::PhaseEvent& e) {
  phase_.bind(1, trial);
  phase_.bind(2, seq);
  phase_.bind(3, static_cast<std::int64_t>(e.mono_ns));
  phase_.bind(4, std::string(common::to_string(e.phase)));
  phase_.exec();
  phase_.reset();
}

void SampleInserter::reset() {
  for (auto* q : {&force_, &position_, &phase_}) {
    q->tryReset();
    q->clearBindings();
  }
}

}  // namespace rig::db::detail
