// rigd's database and what happens when it fails (storage.hpp).
#include "storage.hpp"

#include <spdlog/spdlog.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <boost/asio/post.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "json_line.hpp"
#include "rig/common/time.hpp"
#include "rig/db/recovery.hpp"

namespace rig::rigd {

namespace fs = std::filesystem;
using common::monotonic_ns_now;
using common::unix_ns_now;

namespace {
constexpr auto kRecoveryRetry = std::chrono::seconds(1);
}  // namespace

Storage::Storage(boost::asio::io_context& io, const control::Config& cfg) : io_(io), cfg_(cfg), recovery_timer_(io) {}

Storage::~Storage() = default;

// A corrupt or newer database stops start-up with its own message.
void Storage::open_database() {
  store_ = std::make_unique<db::Store>(db::Store::open(cfg_.database));
  store_->set_operator("rigd");
  import_recovery_files();  // before the abort below: an imported trial end keeps its own reason
  if (int n = store_->abort_running_trials("daemon restart"); n > 0)
    spdlog::warn("{} trial(s) left running by an earlier daemon marked aborted (daemon restart)", n);
}

void Storage::start_writer() {
  db::SampleWriterOptions wo;
  wo.max_latency = std::chrono::milliseconds(cfg_.commit_interval_ms);
  writer_ = std::make_unique<db::SampleWriter>(cfg_.database, wo, [this](const db::WriteError& e) {
    boost::asio::post(io_, [this, e] { on_write_error(e); });
  });
  fs::create_directories(cfg_.recovery_dir);
}

void Storage::on_write_error(const db::WriteError& e) {
  error_ = e.message;
  spdlog::error("storage: {} ({} record(s) kept in memory)", e.message, e.pending_samples);
  if (on_failure_) on_failure_(e.message);
  write_recovery_file();
}

// One recovery file per failure: rewritten (atomically) with everything pending whenever
// more is pending than it holds, removed once the writer has committed it all.
void Storage::write_recovery_file() {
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

void Storage::schedule_recovery_check() {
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

bool Storage::stalled() const {
  return writer_->uncommitted_for_ns(monotonic_ns_now()) >= cfg_.commit_stall_ms * 1'000'000LL;
}

// At start-up, before trials left running are marked aborted: a recovery file of an earlier
// run (killed while the database failed) goes into the database, and is renamed *.imported
// so it is never imported twice (the import is idempotent by (trial, seq) anyway). A file
// that cannot be imported stays for the next start and does not stop this one.
void Storage::import_recovery_files() {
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

void Storage::describe(nlohmann::json& status) const {
  auto ws = writer_->stats();
  const bool stalled = ws.pending > 0 && this->stalled();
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
  status["storage"] = j;
}

void Storage::flush_before_exit() {
  if (!writer_->flush_durable(std::chrono::seconds(5))) {
    spdlog::error("could not commit everything before stopping: {} record(s) go to a recovery file", writer_->pending());
    write_recovery_file();
  }
}

void Storage::shut_down() { recovery_timer_.cancel(); }

// Storage fault injection on the writer's own connection, for the reliability tests
// (tests/reliability): SQLite's PRAGMA query_only makes every write fail with
// SQLITE_READONLY, PRAGMA max_page_count (lowered to the current size) every growth with
// SQLITE_FULL - what a read-only remount or a full disk do, without root. Off unless the
// daemon was started with RIGD_FAULT_INJECTION=1 in its environment.
std::string Storage::inject(const control::InjectRequest& in) {
  const char* on = std::getenv("RIGD_FAULT_INJECTION");
  if (!on || std::string(on) != "1")
    return refusal("fault injection is off (start rigd with RIGD_FAULT_INJECTION=1)");
  std::string sql;
  switch (in.storage) {
    case control::InjectRequest::Storage::readonly: sql = "PRAGMA query_only = 1"; break;
    case control::InjectRequest::Storage::full: sql = "PRAGMA max_page_count = 1"; break;
    case control::InjectRequest::Storage::clear: sql = "PRAGMA query_only = 0; PRAGMA max_page_count = 1073741823"; break;
  }
  std::string error;
  writer_->run_on_connection([&](SQLite::Database& db) {
    try {
      db.exec(sql);
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  spdlog::warn("fault injection: {}{}", sql, error.empty() ? "" : " failed: " + error);
  if (!error.empty()) return refusal(error);
  return json_line({{"ok", true}, {"injected", sql}});
}

}  // namespace rig::rigd
