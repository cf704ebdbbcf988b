// rigd's answers to control requests: status, subscribe, start (trial.cpp), abort, stand
// (stand_control.cpp), and the storage fault injection of the reliability tests.
#include <spdlog/spdlog.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/text.hpp"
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

std::string Daemon::abort_trial(const AbortRequest& request, const db::Caller& caller) {
  // Never refused for its reason (a stop must always get through, from the socket or the
  // web): control characters in it are escaped, as it is logged, stored and printed.
  const AbortRequest a{common::escape_controls(request.reason)};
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

// An instrument's readings are shown only while it answers: the port is open and its
// last reading is younger than its [safety] timeout, and at least 2 s (four frames at the
// CI-600A's factory transmit interval, menu 2202 = 50: 2 frames/s; a slow indicator is
// not a missing one). Otherwise force_n / travel_mm are left out (never the last value of
// a cable that is gone) and last_seen_s says how old the last reading is.
std::string Daemon::status_json() {
  const std::int64_t now_ns = monotonic_ns_now();
  auto describe = [now_ns](bool open, bool seen, std::int64_t seen_ns, int timeout_ms) {
    json d{{"connected", open}};
    const std::int64_t stale_ns = std::max<std::int64_t>(timeout_ms, 2000) * 1'000'000;
    const bool answering = open && seen && now_ns - seen_ns <= stale_ns;
    d["answering"] = answering;
    d["last_seen_s"] = seen ? json((now_ns - seen_ns) * 1e-9) : json(nullptr);
    return std::pair{d, answering};
  };
  json j{{"ok", true}, {"version", common::version()}, {"build", common::build_id()},
         {"state", trial_ ? "running" : (stopping_ ? "stopping" : "idle")}};
  auto [ind, ind_fresh] = describe(indicator_->is_open(), !frame_times_.empty(),
                                   frame_times_.empty() ? 0 : frame_times_.back(), cfg_.safety.indicator_timeout_ms);
  ind["port"] = cfg_.indicator.port;
  ind["frame_rate_hz"] = ind_fresh ? frame_rate_hz() : 0.0;
  if (ind_fresh) ind["force_n"] = last_force_n_;
  ind["error"] = indicator_error_;
  j["indicator"] = ind;
  auto [st, st_fresh] = describe(stand_->is_open(), have_travel_, last_position_mono_ns_, cfg_.safety.stand_timeout_ms);
  st["port"] = cfg_.stand.port;
  if (st_fresh) st["travel_mm"] = last_travel_mm_;
  st["error"] = stand_error_;
  j["stand"] = st;
  j["storage"] = storage_status();
  if (trial_)
    j["trial"] = {{"id", trial_->id}, {"method", trial_->method_name}, {"phase", common::to_string(trial_->runner.phase())},
                  {"depth_mm", trial_->runner.depth_mm()}, {"force_n", last_force_n_},
                  {"force_samples", trial_->n_force}};
  if (last_trial_)
    j["last_trial"] = {{"id", last_trial_->id}, {"status", last_trial_->status}, {"reason", last_trial_->reason},
                       {"compressive_n", nullable(last_trial_->compressive_n)},
                       {"adhesive_n", nullable(last_trial_->adhesive_n)}};
  return json_line(j);
}

}  // namespace rig::rigd
