// SampleWriter: see sample_writer.hpp for the contract. Lock order: write_mutex_ before
// queue_mutex_, never the other way; callbacks run with neither held.
#include "rig/db/sample_writer.hpp"

#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Transaction.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/common/time.hpp"
#include "rig/db/recovery.hpp"
#include "rig/db/store.hpp"
#include "sample_sql.hpp"
#include "store_util.hpp"

namespace rig::db {

struct SampleWriter::Statements {
  explicit Statements(SQLite::Database& db) : insert(db), trial_exists(db, "SELECT 1 FROM trials WHERE id = :id") {}
  // A batch that threw mid-statement leaves it stepped: reset so the retry can bind again.
  void reset() {
    insert.reset();
    trial_exists.tryReset();
    trial_exists.clearBindings();
  }
  detail::SampleInserter insert;
  SQLite::Statement trial_exists;
};

namespace {
template <class T>
void move_append(std::vector<T>& dst, std::vector<T>& src) {
  if (dst.empty()) {
    dst.swap(src);
  } else {
    dst.insert(dst.end(), std::make_move_iterator(src.begin()), std::make_move_iterator(src.end()));
  }
  src.clear();
}
}  // namespace

void SampleWriter::Batch::append(Batch&& newer) {
  move_append(force, newer.force);
  move_append(position, newer.position);
  move_append(phase, newer.phase);
  move_append(contact, newer.contact);
  move_append(finish, newer.finish);
}

void SampleWriter::Batch::clear() {
  force.clear();
  position.clear();
  phase.clear();
  contact.clear();
  finish.clear();
}

SampleWriter::SampleWriter(const std::string& db_path, SampleWriterOptions opt, ErrorCallback on_error)
    : opt_(std::move(opt)), on_error_(std::move(on_error)) {
  if (opt_.max_latency.count() <= 0 || opt_.max_latency > std::chrono::milliseconds(250))
    throw std::invalid_argument("SampleWriter: max_latency must be in (0, 250] ms, got " +
                                std::to_string(opt_.max_latency.count()) + " ms");
  if (opt_.retry_interval.count() <= 0)
    throw std::invalid_argument("SampleWriter: retry_interval must be > 0 ms");
  db_ = std::make_unique<Database>(Database::open(db_path, OpenMode::read_write));
  thread_ = std::thread([this] { run(); });
}

SampleWriter::~SampleWriter() {
  {
    std::lock_guard lk(queue_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  const std::size_t left = pending();
  if (left > 0) {
    if (!opt_.recovery_path.empty()) {
      const auto d = dump_pending(opt_.recovery_path);
      if (d.ok()) spdlog::error("sample writer: {} records could not be committed; written to {}", left, opt_.recovery_path);
      else spdlog::error("sample writer: {} records could not be committed and not dumped: {}", left, d.error);
    } else {
      spdlog::error("sample writer: {} records could not be committed and are lost (no recovery_path)", left);
    }
  }
}

namespace {
// Stamps when the queue goes from empty to not empty (uncommitted_for_ns).
template <class Batch>
void mark_pending_since(const Batch& pending, std::size_t inflight, std::int64_t& since) {
  if (pending.empty() && inflight == 0) since = common::monotonic_ns_now();
}
}  // namespace

void SampleWriter::enqueue(Id trial, const common::ForceSample& s, std::int64_t arrival_mono_ns) {
  std::lock_guard lk(queue_mutex_);
  mark_pending_since(pending_, inflight_size_.load(), pending_since_mono_ns_);
  pending_.force.push_back({trial, s, arrival_mono_ns ? arrival_mono_ns : s.mono_ns});
}

void SampleWriter::enqueue(Id trial, const common::PositionSample& s, std::int64_t arrival_mono_ns) {
  std::lock_guard lk(queue_mutex_);
  mark_pending_since(pending_, inflight_size_.load(), pending_since_mono_ns_);
  pending_.position.push_back({trial, s, arrival_mono_ns ? arrival_mono_ns : s.mono_ns});
}

void SampleWriter::enqueue(Id trial, const common::PhaseEvent& e) {
  std::lock_guard lk(queue_mutex_);
  mark_pending_since(pending_, inflight_size_.load(), pending_since_mono_ns_);
  pending_.phase.push_back({trial, e});
}

void SampleWriter::enqueue_contact(Id trial, double contact_travel_mm, std::int64_t t0_mono_ns) {
  std::lock_guard lk(queue_mutex_);
  mark_pending_since(pending_, inflight_size_.load(), pending_since_mono_ns_);
  pending_.contact.push_back({trial, contact_travel_mm, t0_mono_ns});
}

void SampleWriter::finish_trial(Id trial, TrialStatus status, std::string reason, std::int64_t ended_wall_ns,
                                std::string operator_name, std::optional<Caller> caller) {
  if (status == TrialStatus::running) throw std::invalid_argument("finish_trial: status must be completed or aborted");
  if (ended_wall_ns == 0) ended_wall_ns = common::unix_ns_now();  // when it ended, not when it got written
  std::lock_guard lk(queue_mutex_);
  mark_pending_since(pending_, inflight_size_.load(), pending_since_mono_ns_);
  pending_.finish.push_back({trial, status, std::move(reason), ended_wall_ns, std::move(operator_name),
                             caller ? std::move(*caller) : this_process_caller()});
}

bool SampleWriter::flush_durable(std::chrono::milliseconds timeout) {
  std::unique_lock lk(queue_mutex_);
  const std::uint64_t target = ++flush_requests_;
  wake_.notify_all();
  const bool done = flushed_.wait_for(lk, timeout, [&] { return flushes_done_ >= target; });
  return done && last_flush_ok_;
}

void SampleWriter::run_on_connection(const std::function<void(SQLite::Database&)>& fn) {
  std::exception_ptr err;
  std::function<void(SQLite::Database&)> wrapped = [&](SQLite::Database& db) {
    try {
      fn(db);
    } catch (...) {
      err = std::current_exception();
    }
  };
  std::unique_lock lk(queue_mutex_);
  task_done_.wait(lk, [&] { return !task_; });
  task_ = wrapped;
  wake_.notify_all();
  task_done_.wait(lk, [&] { return !task_; });
  lk.unlock();
  if (err) std::rethrow_exception(err);
}

std::size_t SampleWriter::pending() const {
  std::lock_guard lk(queue_mutex_);
  return pending_.size() + inflight_size_.load();
}

WriterStats SampleWriter::stats() const {
  std::size_t p = pending();
  std::lock_guard lk(stats_mutex_);
  WriterStats s = stats_;
  s.pending = p;
  s.failing = failing_.load();
  s.latency = latency_.summary();
  return s;
}

void SampleWriter::reset_latency() {
  std::lock_guard lk(stats_mutex_);
  latency_.reset();
}

std::int64_t SampleWriter::uncommitted_for_ns(std::int64_t now_mono_ns) const {
  std::lock_guard lk(queue_mutex_);
  if (pending_.empty() && inflight_size_.load() == 0) return 0;
  return now_mono_ns - std::max(last_commit_mono_ns_.load(), pending_since_mono_ns_);
}

// The records of b as recovery-file lines; the raw samples numbered the way write_batch
// will number them (from the committed seqs, else from the database).
std::vector<std::string> SampleWriter::recovery_lines(const Batch& b) {
  auto f_seq = next_force_seq_;
  auto p_seq = next_pos_seq_;
  auto e_seq = next_phase_seq_;
  auto seq = [&](std::map<Id, std::int64_t>& m, detail::RawTable t, Id trial) -> std::int64_t& {
    auto it = m.find(trial);
    if (it == m.end()) it = m.emplace(trial, detail::next_seq(db_->sql(), t, trial)).first;
    return it->second;
  };
  std::vector<std::string> out;
  out.reserve(b.size());
  auto line = [&](const nlohmann::json& j) { out.push_back(j.dump()); };
  for (const auto& r : b.force)
    line({{"kind", "force"}, {"trial_id", r.trial}, {"seq", seq(f_seq, detail::RawTable::force, r.trial)++},
          {"mono_ns", r.s.mono_ns}, {"wall_ns", r.s.wall_ns}, {"force_n", r.s.force_n}, {"stable", r.s.stable},
          {"overload", r.s.overload}, {"net", r.s.net}});
  for (const auto& r : b.position)
    line({{"kind", "position"}, {"trial_id", r.trial}, {"seq", seq(p_seq, detail::RawTable::position, r.trial)++},
          {"mono_ns", r.s.mono_ns}, {"wall_ns", r.s.wall_ns}, {"travel_mm", r.s.travel_mm}});
  for (const auto& r : b.phase)
    line({{"kind", "phase"}, {"trial_id", r.trial}, {"seq", seq(e_seq, detail::RawTable::phase, r.trial)++},
          {"mono_ns", r.e.mono_ns}, {"phase", std::string(common::to_string(r.e.phase))}});
  for (const auto& r : b.contact)
    line({{"kind", "contact"}, {"trial_id", r.trial}, {"contact_travel_mm", r.travel_mm}, {"t0_mono_ns", r.t0_mono_ns}});
  for (const auto& r : b.finish)
    line({{"kind", "finish"}, {"trial_id", r.trial}, {"status", std::string(to_string(r.status))},
          {"reason", r.reason}, {"ended_wall_ns", r.ended_wall_ns}, {"operator", r.operator_name},
          {"caller_uid", r.caller.uid}, {"caller_user", r.caller.user}});
  return out;
}

SampleWriter::DumpResult SampleWriter::dump_pending(const std::string& path) {
  DumpResult res;
  std::vector<std::string> lines;
  try {
    std::lock_guard wl(write_mutex_);  // the in-flight batch and the seq maps are stable while we hold this
    Batch copy;
    {
      std::lock_guard lk(queue_mutex_);
      copy = inflight_;
      Batch newer = pending_;
      copy.append(std::move(newer));
    }
    lines = recovery_lines(copy);
  } catch (const std::exception& e) {  // the seq lookup failed: the database cannot be read
    res.error = std::string("recovery file ") + path + ": numbering the records: " + e.what();
    return res;
  }
  if (auto ec = write_recovery_file(path, lines)) {
    res.error = "recovery file " + path + ": " + ec.message();
    return res;
  }
  res.records = lines.size();
  return res;
}

// One function on purpose: the writer thread's loop, whose order is the durability contract
// (take the queue under write_mutex_, commit, report the error, then release flush waiters).
void SampleWriter::run() {
  using clock = std::chrono::steady_clock;
  // A sample enqueued just after a commit waits one interval plus the next commit's
  // duration: half of max_latency leaves the other half for the commit itself.
  const auto interval = opt_.max_latency / 2;
  auto next = clock::now() + interval;
  for (;;) {
    std::function<void(SQLite::Database&)> task;
    bool durable = false, stopping = false;
    std::uint64_t flush_target = 0;
    {
      std::unique_lock lk(queue_mutex_);
      wake_.wait_until(lk, next, [&] { return stop_ || flush_requests_ > flushes_done_ || task_; });
      if (task_) task = task_;
      durable = flush_requests_ > flushes_done_;
      flush_target = flush_requests_;
      stopping = stop_;
      if (!task && !durable && !stopping && clock::now() < next) continue;
    }
    if (task) {
      {
        std::lock_guard wl(write_mutex_);
        task(db_->sql());
      }
      std::lock_guard lk(queue_mutex_);
      task_ = nullptr;
      task_done_.notify_all();
      continue;
    }

    std::optional<WriteError> error;
    bool ok = true;
    const auto began = clock::now();
    {
      std::lock_guard wl(write_mutex_);
      {
        std::lock_guard lk(queue_mutex_);
        inflight_.append(std::move(pending_));
        pending_.clear();
        inflight_size_ = inflight_.size();
      }
      if (!inflight_.empty()) {
        ok = write_batch(inflight_, durable, error);
        if (ok) inflight_.clear();
      } else if (durable && !failing_) {
        ok = make_durable();
      } else if (durable) {
        ok = false;
      }
      inflight_size_ = inflight_.size();
    }
    if (error && on_error_) {
      try {
        on_error_(*error);
      } catch (const std::exception& e) {
        spdlog::error("sample writer: error callback threw: {}", e.what());
      }
    }
    if (durable) {
      std::lock_guard lk(queue_mutex_);
      flushes_done_ = flush_target;
      last_flush_ok_ = ok;
      flushed_.notify_all();
    }
    if (stopping) {
      stmts_.reset();  // finalized on the writer thread, before db_ closes
      return;
    }
    // The other connections' turn: SQLite's busy handler is not fair (a waiting BEGIN
    // IMMEDIATE is retried about 60 times in its 5 s timeout, and a retry that lands inside
    // our next transaction fails again), so a writer whose commits outlast the interval
    // would hold the lock back to back and starve rigd's Store and the rig commands into
    // "database is locked". The lock stays free for at least a quarter of the time the
    // commit held it: a waiting writer's retries then all miss with a chance below 0.8^60.
    const auto held = clock::now() - began;
    next = clock::now() + std::max<clock::duration>(ok ? interval : opt_.retry_interval, held / 4);
  }
}

bool SampleWriter::make_durable() {
  // Nothing new to commit: earlier commits (synchronous=NORMAL) are made durable by a
  // checkpoint, which syncs the WAL before copying it into the database file. A checkpoint
  // that could not finish (another connection holds the lock) leaves them undurable: the
  // flush is not ok then.
  try {
    if (db_->checkpoint_full()) return true;
    spdlog::warn("sample writer: checkpoint for a durable flush did not complete (database busy)");
  } catch (const SQLite::Exception& e) {
    spdlog::warn("sample writer: checkpoint for a durable flush failed: {}", e.what());
  }
  return false;
}

// One batch in one transaction: insert_batch, then note_committed, or on any SQLite error
// (full disk, read-only, I/O, busy) a rollback and note_commit_failure, the batch kept.
bool SampleWriter::write_batch(Batch& b, bool durable, std::optional<WriteError>& error) {
  auto& db = db_->sql();
  // seq continues per trial from what the database holds; the maps are only updated once
  // the transaction committed, so a rolled-back batch is retried with the same numbers.
  auto f_seq = next_force_seq_;
  auto p_seq = next_pos_seq_;
  auto e_seq = next_phase_seq_;
  BatchCounts n;
  try {
    if (durable) db.exec("PRAGMA synchronous = FULL");  // this commit fsyncs the WAL
    SQLite::Transaction tx(db, SQLite::TransactionBehavior::IMMEDIATE);
    n = insert_batch(db, b, f_seq, p_seq, e_seq);
    tx.commit();
    if (durable) db.exec("PRAGMA synchronous = NORMAL");
  } catch (const SQLite::Exception& e) {
    if (durable) {
      try {
        db.exec("PRAGMA synchronous = NORMAL");
      } catch (const SQLite::Exception&) {
      }
    }
    note_commit_failure(b.size(), e.getExtendedErrorCode(), e.what(), error);
    return false;
  }
  note_committed(b, n, std::move(f_seq), std::move(p_seq), std::move(e_seq));
  return true;
}

SampleWriter::BatchCounts SampleWriter::insert_batch(SQLite::Database& db, const Batch& b, SeqMap& f_seq,
                                                     SeqMap& p_seq, SeqMap& e_seq) {
  if (!stmts_) stmts_ = std::make_unique<Statements>(db);
  stmts_->reset();
  BatchCounts n;
  std::map<Id, bool> known;
  auto exists = [&](Id trial) {
    auto it = known.find(trial);
    if (it != known.end()) return it->second;
    auto& q = stmts_->trial_exists;
    q.bind(1, trial);
    const bool e = q.executeStep();
    q.reset();
    if (!e) spdlog::error("sample writer: records for unknown trial {} rejected", trial);
    known[trial] = e;
    return e;
  };
  auto seq = [&](SeqMap& m, detail::RawTable t, Id trial) -> std::int64_t& {
    auto it = m.find(trial);
    if (it == m.end()) it = m.emplace(trial, detail::next_seq(db, t, trial)).first;
    return it->second;
  };
  auto& ins = stmts_->insert;
  for (const auto& r : b.force) {
    if (!exists(r.trial)) { ++n.rejected; continue; }
    ins.force(r.trial, seq(f_seq, detail::RawTable::force, r.trial)++, r.s);
    ++n.force;
  }
  for (const auto& r : b.position) {
    if (!exists(r.trial)) { ++n.rejected; continue; }
    ins.position(r.trial, seq(p_seq, detail::RawTable::position, r.trial)++, r.s);
    ++n.position;
  }
  for (const auto& r : b.phase) {
    if (!exists(r.trial)) { ++n.rejected; continue; }
    ins.phase(r.trial, seq(e_seq, detail::RawTable::phase, r.trial)++, r.e);
    ++n.phase;
  }
  for (const auto& c : b.contact) {
    if (!exists(c.trial)) { ++n.rejected; continue; }
    detail::set_contact(db, c.trial, c.travel_mm, c.t0_mono_ns);
  }
  for (const auto& f : b.finish) {
    if (!exists(f.trial)) { ++n.rejected; continue; }
    try {
      detail::finish_trial(db, f.operator_name, f.caller, f.trial, f.status, f.reason, f.ended_wall_ns);
    } catch (const StoreError& e) {  // a logic error (already finished), not a storage fault
      spdlog::error("sample writer: trial {}: {}", f.trial, e.what());
      ++n.rejected;
    }
  }
  return n;
}

void SampleWriter::note_commit_failure(std::size_t records, int extended_code, const std::string& what,
                                       std::optional<WriteError>& error) {
  std::string msg = "committing " + std::to_string(records) + " records to " + db_->path() + ": " + what;
  {
    std::lock_guard lk(stats_mutex_);
    ++stats_.failed_commits;
    stats_.last_error = msg;
  }
  if (!failing_.exchange(true)) {
    spdlog::error("sample writer: {} (keeping them in memory, retrying every {} ms)", msg,
                  opt_.retry_interval.count());
    std::size_t queued = 0;
    {
      std::lock_guard lk(queue_mutex_);
      queued = pending_.size();
    }
    error = WriteError{extended_code, msg, records + queued};
  }
}

void SampleWriter::note_committed(const Batch& b, const BatchCounts& n, SeqMap&& f_seq, SeqMap&& p_seq,
                                  SeqMap&& e_seq) {
  const std::int64_t committed_ns = common::monotonic_ns_now();
  last_commit_mono_ns_ = committed_ns;
  next_force_seq_ = std::move(f_seq);
  next_pos_seq_ = std::move(p_seq);
  next_phase_seq_ = std::move(e_seq);
  if (failing_.exchange(false)) spdlog::info("sample writer: committing again ({} records)", b.size());
  std::lock_guard lk(stats_mutex_);
  for (const auto& r : b.force) latency_.add(committed_ns - r.arrival_ns);
  for (const auto& r : b.position) latency_.add(committed_ns - r.arrival_ns);
  stats_.committed_force += n.force;
  stats_.committed_position += n.position;
  stats_.committed_phase += n.phase;
  stats_.rejected += n.rejected;
  ++stats_.batches;
}

}  // namespace rig::db
