#pragma once
// rigd's database: the store (db::Store: trials, methods, specimens, the audit log) and the
// sample writer (db::SampleWriter: its own connection and thread, commits every
// [storage] commit_interval_ms), and what happens when they fail: the recovery file
// (written durably, retried while the recovery folder's disk is full too), the watch on
// commits that stop without an error, the import of recovery files at start-up, and what
// `rig status` says meanwhile. Nothing here drops a sample: the SampleWriter keeps every
// record in memory until the database takes it. The trial session writes the samples;
// a write error is handed to the failure callback (the daemon's wiring aborts the trial).
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "rig/control/config.hpp"
#include "rig/control/control_protocol.hpp"
#include "rig/db/sample_writer.hpp"
#include "rig/db/store.hpp"

namespace rig::rigd {

class Storage {
 public:
  Storage(boost::asio::io_context& io, const control::Config& cfg);
  ~Storage();

  // Start-up, in this order (the daemon reads the last contact point between them). Opens
  // the database (a corrupt, foreign or newer file throws with its own message), imports
  // the recovery files of an earlier run, marks trials left running as aborted.
  void open_database();
  void start_writer();  // and makes the recovery folder
  // A write error: called on the io_context after the error is logged, before the
  // recovery file is written.
  void on_failure(std::function<void(const std::string& message)> cb) { on_failure_ = std::move(cb); }

  db::Store& store() { return *store_; }
  db::SampleWriter& writer() { return *writer_; }
  bool failing() const { return writer_->failing(); }
  const std::string& error() const { return error_; }  // the last write error
  // Records have waited for a commit for [storage] commit_stall_ms or more.
  bool stalled() const;
  // `status`'s "storage".
  void describe(nlohmann::json& status) const;
  // `{"cmd":"inject","storage":...}` (tests/reliability): the reply line.
  std::string inject(const control::InjectRequest& in);
  // Shutdown: commit durably; what cannot be committed within 5 s goes to a recovery file.
  void flush_before_exit();
  void shut_down();  // no more recovery checks

 private:
  void on_write_error(const db::WriteError& e);
  void write_recovery_file();
  void schedule_recovery_check();
  void import_recovery_files();

  boost::asio::io_context& io_;
  const control::Config& cfg_;
  std::unique_ptr<db::Store> store_;         // declared before the writer: it outlives it, as before
  std::unique_ptr<db::SampleWriter> writer_;
  boost::asio::steady_timer recovery_timer_;
  std::function<void(const std::string&)> on_failure_;
  std::string error_;
  struct Recovery {  // the recovery file of the current storage failure
    std::string path, error;
    std::size_t records = 0;
    bool check_armed = false;
  };
  Recovery recovery_;
};

}  // namespace rig::rigd
