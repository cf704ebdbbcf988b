// rigd's answers to control requests: status, subscribe, start (trial.cpp), abort, stand
// (stand_control.cpp), and the storage fault injection of the reliability tests.
#include <spdlog/spdlog.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/time.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using json = nlohmann::json;

// A start or an abort is recorded with the client's uid (SO_PEERCRED, taken by the
// control server at accept) and its passwd name; the operator name it sends is extra.
std::string Daemon::handle(const Request& req, ControlSession& s) {
  if (std::holds_alternative<StatusRequest>(req)) return status_json();
  if (std::holds_alternative<SubscribeRequest>(req)) return json_line({{"ok", true}, {"subscribed", true}});
  const db::Caller caller = db::caller_of_uid(s.peer_uid());
  if (const auto* a = std::get_if<AbortRequest>(&req)) return abort_trial(*a, caller);
  if (const auto* in = std::get_if<InjectRequest>(&req)) return inject(*in);
  if (const auto* st = std::get_if<StandRequest>(&req)) return stand_request(*st, caller);
  return start_trial(std::get<StartRequest>(req), caller);
}

std::string Daemon::abort_trial(const AbortRequest& a, const db::Caller& caller) {
  if (!trial_) {
    // A motion outside a trial (`rig stand`, a retreat) is stopped and watched to rest.
    if (motion_) {
      spdlog::warn("abort with no trial running ({}): {} stopped", a.reason, motion_->what);
      feed_motion([&a](daq::StandMotion& m) { m.stop(a.reason, monotonic_ns_now()); });
      return json_line({{"ok", true}, {"aborted", false}, {"stopped", true}});
    }
    // Nothing to abort, but the operator wants the crosshead stopped: stop it anyway.
    if (!stand_->is_open()) return refusal("no trial is running and the stand is not connected: stop not sent");
    if (auto st = stand_->stop_now(); !st) return refusal(st.error().message);
    arm_stop_confirmation();
    spdlog::warn("abort with no trial running ({}): stand told to stop", a.reason);
    return json_line({{"ok", true}, {"aborted", false}, {"stopped", true}});
  }
  const db::Id id = trial_->id;
  trial_->aborted_by = caller;
  feed_runner([&a](daq::TrialRunner& r) { r.abort(a.reason, monotonic_ns_now()); });
  return json_line({{"ok", true}, {"trial_id", id}, {"aborted", true}});
}

// Storage fault injection on the writer's own connection, for the reliability tests
// (tests/reliability): SQLite's PRAGMA query_only makes every write fail with
// SQLITE_READONLY, PRAGMA max_page_count (lowered to the current size) every growth with
// SQLITE_FULL - what a read-only remount or a full disk do, without root. Off unless the
// daemon was started with RIGD_FAULT_INJECTION=1 in its environment.
std::string Daemon::inject(const InjectRequest& in) {
  const char* on = std::getenv("RIGD_FAULT_INJECTION");
  if (!on || std::string(on) != "1")
    return refusal("fault injection is off (start rigd with RIGD_FAULT_INJECTION=1)");
  std::string sql;
  switch (in.storage) {
    case InjectRequest::Storage::readonly: sql = "PRAGMA query_only = 1"; break;
    case InjectRequest::Storage::full: sql = "PRAGMA max_page_count = 1"; break;
    case InjectRequest::Storage::clear: sql = "PRAGMA query_only = 0; PRAGMA max_page_count = 1073741823"; break;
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

std::string Daemon::status_json() {
  json j{{"ok", true}, {"version", common::version()}, {"build", common::build_id()},
         {"state", trial_ ? "running" : (stopping_ ? "stopping" : "idle")}};
  j["indicator"] = {{"connected", indicator_->is_open()}, {"port", cfg_.indicator.port},
                    {"frame_rate_hz", frame_rate_hz()}, {"force_n", last_force_n_}, {"error", indicator_error_}};
  j["stand"] = {{"connected", stand_->is_open()}, {"port", cfg_.stand.port}, {"travel_mm", last_travel_mm_},
                {"error", stand_error_}};
  j["storage"] = storage_status();
  if (trial_)
    j["trial"] = {{"id", trial_->id}, {"method", trial_->method_name}, {"phase", common::to_string(trial_->runner.phase())},
                  {"depth_mm", trial_->runner.depth_mm()}, {"force_n", last_force_n_},
                  {"force_samples", trial_->n_force}};
  if (last_trial_)
    j["last_trial"] = {{"id", last_trial_->id}, {"status", last_trial_->status}, {"reason", last_trial_->reason},
                       {"compressive_n", last_trial_->compressive_n}, {"adhesive_n", last_trial_->adhesive_n}};
  return json_line(j);
}

}  // namespace rig::rigd
