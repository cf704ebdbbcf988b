// rigd and a failing database: the abort of the running trial, the recovery file (written
// durably, retried while the recovery folder's disk is full too), the watch on commits
// that stop without an error, the import of recovery files at start-up, and what
// `rig status` says meanwhile. Nothing here drops a sample: the SampleWriter keeps every
// record in memory until the database takes it.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "rig/common/time.hpp"
#include "rig/db/recovery.hpp"

namespace rig::rigd {

namespace fs = std::filesystem;
using common::monotonic_ns_now;
using common::unix_ns_now;

namespace {
constexpr auto kRecoveryRetry = std::chrono::seconds(1);
}  // namespace

void Daemon::on_storage_error(const db::WriteError& e) {
  storage_error_ = e.message;
  spdlog::error("storage: {} ({} record(s) kept in memory)", e.message, e.pending_samples);
  feed_runner([&e](daq::TrialRunner& r) { r.abort("storage failure: " + e.message, monotonic_ns_now()); });
  write_recovery_file();
}

// One recovery file per failure: rewritten (atomically) with everything pending whenever
// more is pending than it holds, removed once the writer has committed it all.
void Daemon::write_recovery_file() {
  if (recovery_.path.empty()) recovery_.path = cfg_.recovery_dir + "/pending-" + std::to_string(unix_ns_now()) + ".jsonl";
  const auto d = writer_->dump_pending(recovery_.path);
  if (d.ok()) {
    if (!recovery_.error.empty() || d.records != recovery_.records)
      spdlog::error("storage: {} pending record(s) written to {}; they stay queued and are committed when the "
                    "database accepts writes again", d.records, recovery_.path);
    recovery_.records = d.records;
    recovery_.error.clear();
  } else if (d.error != recovery_.error) {
    recovery_.error = d.error;
    spdlog::error("storage: {}: the records stay in memory, retried every {} s", d.error, kRecoveryRetry.count());
  }
  schedule_recovery_check();
}

void Daemon::schedule_recovery_check() {
  if (recovery_.check_armed) return;
  recovery_.check_armed = true;
  recovery_timer_.expires_after(kRecoveryRetry);
  recovery_timer_.async_wait([this](boost::system::error_code ec) {
    recovery_.check_armed = false;
    if (ec || recovery_.path.empty()) return;
    if (writer_->pending() == 0) {
      // The database has every record the file holds: the file would only be imported as
      // duplicates (skipped by seq), so it goes.
      std::error_code rm;
      fs::remove(recovery_.path, rm);
      spdlog::info("storage: everything committed; recovery file {} removed", recovery_.path);
      recovery_ = {};
      return;
    }
    if (!recovery_.error.empty() || writer_->pending() != recovery_.records) write_recovery_file();
    else schedule_recovery_check();
  });
}

// Called by the tick while a trial runs: records waiting longer than commit_stall_ms
// abort it, naming the storage as the cause.
void Daemon::check_commit_stall() {
  if (!trial_ || trial_->runner.finished()) return;
  const std::int64_t waited_ns = writer_->uncommitted_for_ns(monotonic_ns_now());
  if (waited_ns < cfg_.commit_stall_ms * 1'000'000LL) return;
  const std::string why = fmt::format("storage: no commit for {:.1f} s while samples are pending (the database "
                                      "is busy or its disk does not answer)", waited_ns * 1e-9);
  spdlog::error("trial {}: {}", trial_->id, why);
  feed_runner([&why](daq::TrialRunner& r) { r.abort(why, monotonic_ns_now()); });
}

bool Daemon::storage_stalled() const {
  return writer_->uncommitted_for_ns(monotonic_ns_now()) >= cfg_.commit_stall_ms * 1'000'000LL;
}

// At start-up, before trials left running are marked aborted: a recovery file of an earlier
// run (killed while the database failed) goes into the database, and is renamed *.imported
// so it is never imported twice (the import is idempotent by (trial, seq) anyway). A file
// that cannot be imported stays for the next start and does not stop this one.
void Daemon::import_recovery_files() {
  std::error_code ec;
  if (!fs::is_directory(cfg_.recovery_dir, ec)) return;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cfg_.recovery_dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      const auto r = db::import_recovery_file(store_->sql(), f.string(), "rigd");
      fs::rename(f, fs::path(f.string() + ".imported"));
      spdlog::warn("recovery file {} imported: {} force, {} position, {} phase record(s), {} trial end(s); {} "
                   "already stored, {} for unknown trials", f.string(), r.force, r.position, r.phase, r.finish,
                   r.already_stored, r.unknown_trial);
    } catch (const std::exception& e) {
      spdlog::error("recovery file {} not imported (kept for the next start): {}", f.string(), e.what());
    }
  }
}

nlohmann::json Daemon::storage_status() const {
  auto ws = writer_->stats();
  const bool stalled = ws.pending > 0 && storage_stalled();
  nlohmann::json j{{"database", cfg_.database}, {"ok", !ws.failing && !stalled},
                   {"error", ws.failing ? ws.last_error : (stalled ? "no commit for over " +
                                 std::to_string(cfg_.commit_stall_ms) + " ms" : "")},
                   {"pending", ws.pending}, {"commit_p50_ms", ws.latency.p50_ms}, {"commit_p99_ms", ws.latency.p99_ms},
                   {"commit_samples", ws.latency.count}};
  if (ws.failing || stalled) {
    j["held_in_memory"] = ws.pending;
    j["message"] = fmt::format("storage: {} samples held in memory, not yet written: {}", ws.pending,
                               j["error"].get<std::string>());
  }
  if (!recovery_.path.empty()) {
    j["recovery_file"] = recovery_.path;
    j["recovery_error"] = recovery_.error;
  }
  return j;
}

}  // namespace rig::rigd
