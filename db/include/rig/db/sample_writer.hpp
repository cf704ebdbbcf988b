#pragma once
// SampleWriter: the daemon's path into the database.
//
// enqueue() is called from the event-loop thread and never touches SQLite: it appends to
// in-memory vectors under a mutex that the writer thread only holds to swap them out.
// The writer thread owns its own connection and commits everything pending in one
// transaction (prepared statements) every commit_interval (= max_latency / 2, so a
// sample waits at most one interval plus one commit: well inside max_latency). After a
// commit the write lock stays free for at least a quarter of the time the commit held it,
// so the other connections' writers (rigd's Store, rig commands) are never starved by a
// writer that falls behind (README "Durability and failures").
//
// Samples keep their order per trial: seq is assigned by the writer, continuing from
// what the database holds. Trial status changes (finish_trial) are queued behind the
// samples enqueued before them and written in the same transaction as those samples.
//
// On a write error (SQLITE_FULL, READONLY, IOERR, BUSY, ...) the batch is rolled back and
// kept: nothing is dropped. The error is reported once through on_error (from the writer
// thread: post it to your event loop) and the writer retries every retry_interval; the
// next successful commit clears the error (a later failure is reported again).
// The callback must not call flush_durable() or run_on_connection() (they wait for the
// writer thread, which is running the callback); enqueue, finish_trial, dump_pending,
// pending and stats are fine.
// dump_pending() writes everything not yet committed to a recovery file (rig/db/recovery.hpp).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "rig/common/samples.hpp"
#include "rig/db/database.hpp"
#include "rig/db/latency.hpp"
#include "rig/db/records.hpp"

namespace rig::db {

struct SampleWriterOptions {
  // Upper bound on frame-arrival -> commit, when SQLite keeps up. Must be in (0, 250] ms
  // (the store's goal: every sample committed no later than 250 ms after it arrived).
  std::chrono::milliseconds max_latency{100};
  // After a failed commit, wait this long before trying again.
  std::chrono::milliseconds retry_interval{200};
  // If not empty, the destructor appends what it could not commit to this file
  // (dump_pending) instead of only logging how much was lost.
  std::string recovery_path;
};

struct WriteError {
  int sqlite_code = 0;           // extended result code (SQLITE_FULL = 13, READONLY = 8, ...)
  std::string message;           // SQLite's message with what was being written
  std::size_t pending_samples = 0;
};

struct WriterStats {
  std::uint64_t committed_force = 0, committed_position = 0, committed_phase = 0;
  std::uint64_t batches = 0, failed_commits = 0;
  std::uint64_t rejected = 0;     // records for a trial id that does not exist (logged, dropped)
  std::size_t pending = 0;        // records (samples + trial updates) not yet committed
  bool failing = false;           // the last commit attempt failed
  std::string last_error;
  LatencySummary latency;         // frame arrival -> commit, force and position samples
};

class SampleWriter {
 public:
  using ErrorCallback = std::function<void(const WriteError&)>;

  // Opens its own read-write connection (Database::open: migrates, refuses corrupt/newer
  // files by throwing) and starts the writer thread.
  explicit SampleWriter(const std::string& db_path, SampleWriterOptions opt = {},
                        ErrorCallback on_error = {});
  // Stops the thread after a last attempt to commit what is pending (see pending()).
  ~SampleWriter();
  SampleWriter(const SampleWriter&) = delete;
  SampleWriter& operator=(const SampleWriter&) = delete;

  // Never blocks on SQLite. arrival_mono_ns is the host monotonic time the frame arrived
  // (for the latency figure); 0 = the sample's own mono_ns (the daemon stamps it on arrival).
  void enqueue(Id trial, const common::ForceSample& s, std::int64_t arrival_mono_ns = 0);
  void enqueue(Id trial, const common::PositionSample& s, std::int64_t arrival_mono_ns = 0);
  void enqueue(Id trial, const common::PhaseEvent& e);
  // Store::set_contact, through the queue.
  void enqueue_contact(Id trial, double contact_travel_mm, std::int64_t t0_mono_ns);
  // Store::complete_trial / abort_trial, through the queue (after the samples already
  // enqueued for it). status must be completed or aborted. Audited like the Store's, with
  // caller (default: this process).
  void finish_trial(Id trial, TrialStatus status, std::string reason = {},
                    std::int64_t ended_wall_ns = 0, std::string operator_name = {},
                    std::optional<Caller> caller = std::nullopt);

  // Commit everything enqueued so far now, durably: that commit runs with
  // synchronous=FULL, which in WAL mode fsyncs the WAL, so it (and every earlier commit)
  // survives a power cut. Blocks the caller up to `timeout`; false if not everything
  // could be committed (the writer is failing, or time ran out) - nothing is lost then,
  // it stays pending.
  bool flush_durable(std::chrono::milliseconds timeout = std::chrono::seconds(5));

  // Writes every record not yet committed to the recovery file at path (replacing it,
  // durably: write_recovery_file), the raw samples with the seq they get when committed,
  // so importing the file after the writer did commit them adds nothing. Pending records
  // stay pending (a later successful commit still stores them). Never throws: a file that
  // cannot be written (the recovery folder's disk is full too) is reported in the result.
  struct DumpResult {
    std::size_t records = 0;
    std::string error;  // empty: written
    bool ok() const { return error.empty(); }
  };
  DumpResult dump_pending(const std::string& path);

  // How long records have been waiting without a commit: 0 when nothing is pending, else
  // the time since the last successful commit or since the oldest pending record was
  // enqueued, whichever is later. A writer blocked in SQLite (another connection holding
  // the write lock, a hung disk) shows here long before it reports an error.
  std::int64_t uncommitted_for_ns(std::int64_t now_mono_ns) const;

  // Runs fn on the writer's connection, between batches, and waits for it. For tests and
  // fault injection (PRAGMA max_page_count, query_only).
  void run_on_connection(const std::function<void(SQLite::Database&)>& fn);

  std::size_t pending() const;
  bool failing() const { return failing_.load(); }
  WriterStats stats() const;
  void reset_latency();

 private:
  struct Contact { Id trial; double travel_mm; std::int64_t t0_mono_ns; };
  struct Finish { Id trial; TrialStatus status; std::string reason; std::int64_t ended_wall_ns; std::string operator_name; Caller caller; };
  struct ForceRec { Id trial; common::ForceSample s; std::int64_t arrival_ns; };
  struct PosRec { Id trial; common::PositionSample s; std::int64_t arrival_ns; };
  struct PhaseRec { Id trial; common::PhaseEvent e; };
  // Control records are ordered after the samples of the same batch.
  struct Batch {
    std::vector<ForceRec> force;
    std::vector<PosRec> position;
    std::vector<PhaseRec> phase;
    std::vector<Contact> contact;
    std::vector<Finish> finish;
    std::size_t size() const { return force.size() + position.size() + phase.size() + contact.size() + finish.size(); }
    bool empty() const { return size() == 0; }
    void append(Batch&& newer);  // newer's records go after this batch's
    void clear();
  };

  // What one batch inserted (and rejected: records of a trial the database does not have).
  struct BatchCounts { std::uint64_t force = 0, position = 0, phase = 0, rejected = 0; };
  using SeqMap = std::map<Id, std::int64_t>;

  void run();
  bool write_batch(Batch& b, bool durable, std::optional<WriteError>& error);  // true on commit
  // Inside write_batch's transaction: every record of b, numbered from the seq maps.
  BatchCounts insert_batch(SQLite::Database& db, const Batch& b, SeqMap& f_seq, SeqMap& p_seq, SeqMap& e_seq);
  // After a rollback: the stats, and the error reported once per run of failures.
  void note_commit_failure(std::size_t records, int extended_code, const std::string& what,
                           std::optional<WriteError>& error);
  // After a commit: the seq maps, latencies and counts.
  void note_committed(const Batch& b, const BatchCounts& n, SeqMap&& f_seq, SeqMap&& p_seq, SeqMap&& e_seq);
  bool make_durable();  // false if the checkpoint did not complete
  std::vector<std::string> recovery_lines(const Batch& b);  // under write_mutex_

  SampleWriterOptions opt_;
  ErrorCallback on_error_;
  std::unique_ptr<Database> db_;
  // The writer thread's prepared statements, kept from its first batch to its end (a batch
  // every commit interval re-prepared them: SQL parsing on every commit). Writer thread only.
  struct Statements;
  std::unique_ptr<Statements> stmts_;

  mutable std::mutex queue_mutex_;       // guards pending_ (held by enqueue for a push_back)
  Batch pending_;
  Batch inflight_;                       // writer thread, under write_mutex_
  std::atomic<std::size_t> inflight_size_{0};
  mutable std::mutex write_mutex_;       // held by the writer while a batch is out of pending_
  std::condition_variable wake_;
  bool stop_ = false;
  std::uint64_t flush_requests_ = 0;     // guarded by queue_mutex_
  std::uint64_t flushes_done_ = 0;       // guarded by queue_mutex_
  bool last_flush_ok_ = false;           // guarded by queue_mutex_
  std::condition_variable flushed_;
  std::function<void(SQLite::Database&)> task_;  // guarded by queue_mutex_
  std::condition_variable task_done_;

  std::map<Id, std::int64_t> next_force_seq_, next_pos_seq_, next_phase_seq_;  // writer thread
  std::atomic<bool> failing_{false};
  std::atomic<std::int64_t> last_commit_mono_ns_{0};
  std::int64_t pending_since_mono_ns_ = 0;  // guarded by queue_mutex_
  mutable std::mutex stats_mutex_;
  WriterStats stats_;
  LatencyHistogram latency_;
  bool error_reported_ = false;  // writer thread

  std::thread thread_;
};

}  // namespace rig::db
