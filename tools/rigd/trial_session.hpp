#pragma once
// A trial in rigd: the start (its checks, the runner's configuration, the instrument
// settings stored with it, the stand's own limits), the runner (daq::TrialRunner, pure)
// fed with the instruments' samples, faults and the tick, its actions carried out on the
// instruments, every sample written (Storage's writer), the phase, live and end events, the
// end (committed durably, results computed), and the retreat above the contact point after
// an abort (a move of the motion session). One trial at a time; none while the stand moves
// outside a trial. The contact point of the last trial that found one is kept here: a start
// below it is refused, and `rig stand return` goes above it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rig/control/config.hpp"
#include "rig/control/control_protocol.hpp"
#include "events.hpp"
#include "instruments.hpp"
#include "rig/daq/trial_runner.hpp"
#include "rig/db/store.hpp"
#include "storage.hpp"
#include "ticker.hpp"

namespace rig::rigd {

class MotionSession;

// The contact point of the last trial that found one (this run, else the database's
// trials.contact_travel_mm at start-up) and its method's park height above it.
struct LastContact {
  db::Id trial_id = 0;
  double travel_mm = 0.0, return_height_mm = 10.0;
};

class TrialSession {
 public:
  // References to the daemon's other objects, which outlive it (the motion session may not
  // be constructed yet: it is only used once the loop runs).
  TrialSession(const control::Config& cfg, Instruments& instruments, Storage& storage, MotionSession& motion, Events& events,
               Ticker& ticker);

  void load_last_contact();  // start-up, from the database (after the recovery import)
  // `start`: the reply line ({"ok":true,"trial_id":...} or the refusal).
  std::string start(const control::StartRequest& r, const db::Caller& caller);
  // A client's abort of the running trial (a trial runs: running()); its reason already
  // escaped (MotionSession::abort). Never refused.
  std::string abort(const control::AbortRequest& a, const db::Caller& caller);
  // rigd's own abort (a storage failure); nothing when no trial runs.
  void abort_by_rigd(const std::string& reason);
  // SIGTERM/SIGINT: no more starts or retreats; the running trial is aborted with `reason`.
  // True if a trial was running.
  bool shut_down(const std::string& reason);

  // The instruments' events. on_force/on_position: false when no trial runs (the event is
  // the motion session's).
  bool on_force(const common::ForceSample& raw);
  bool on_position(const common::PositionSample& p);
  void on_fault(const std::string& what);
  void on_tick(std::int64_t now_ns);  // the runner's timeouts and the commit stall

  bool running() const { return trial_.has_value(); }
  std::optional<db::Id> running_id() const;
  bool stopping() const { return stopping_; }
  const std::optional<LastContact>& last_contact() const { return last_contact_; }
  // `status`'s "state", "trial" and "last_trial".
  void describe(nlohmann::json& status) const;

 private:
  struct ActiveTrial {
    ActiveTrial(db::Id trial_id, std::string method, daq::TrialRunner r, std::int64_t started_ns)
        : id(trial_id), method_name(std::move(method)), runner(std::move(r)), started_mono_ns(started_ns) {}
    db::Id id = 0;
    std::string method_name;
    daq::TrialRunner runner;
    std::int64_t started_mono_ns = 0;
    std::size_t n_force = 0, n_position = 0;
    std::int64_t last_live_ns = 0;
    std::optional<db::Caller> aborted_by;  // a control client's abort; else rigd itself ends it
    daq::StandLimits stand_limits;         // the stand's own limits now programmed (g/h)
    daq::RunningPeaks peaks;               // for the live display
    std::optional<double> expected_surface_mm;  // travel of the last contact, when one is known
  };
  struct LastTrial {
    db::Id id = 0;
    std::string status, reason;
    // Empty for a phase the trial did not reach (or results not computed): sent as null.
    std::optional<double> compressive_n, adhesive_n;
    bool committed = false;  // the end is durably in the database
  };

  // The lifecycle (trial_session.cpp).
  void feed(const std::function<void(daq::TrialRunner&)>& event);
  void execute_actions();
  void publish_phase_events();
  std::string live_sample_event(const ActiveTrial& t, const common::ForceSample& zeroed) const;
  void finish_if_done();
  LastTrial commit_end(const ActiveTrial& t);
  void retreat_after_abort(const daq::TrialRunner& r, db::Id trial_id);
  void check_commit_stall();
  void tighten_stand_limits_at_contact();

  // The start (trial_start.cpp).
  std::optional<std::string> not_ready_to_start() const;
  std::optional<std::string> start_problem(const common::TestMethod& method, double rate) const;
  std::optional<common::TestMethod> method_for_start(const control::StartRequest& r, std::string& why);
  daq::RunnerConfig runner_config(const common::TestMethod& method, double frame_rate_hz) const;
  std::string instrument_settings_json(const daq::RunnerConfig& rc, double frame_rate_hz) const;
  daq::StandLimits stand_limits_for(const common::TestMethod& method) const;

  const control::Config& cfg_;
  Instruments& instruments_;
  Storage& storage_;
  MotionSession& motion_;
  Events& events_;
  Ticker& ticker_;
  std::optional<ActiveTrial> trial_;
  std::optional<LastTrial> last_trial_;
  std::optional<LastContact> last_contact_;
  bool stopping_ = false;
};

}  // namespace rig::rigd
