#pragma once
// The stand's motion outside a trial: `rig stand up|down|jog|return` and the moves rigd
// makes itself (the retreat after an abort, started by the trial session), each one
// daq::StandMotion (pure) fed with the instruments' readings and the tick, its end logged
// and broadcast as a "stand" event; the stop-class requests (`rig abort`, `rig stand stop`:
// abort the trial, else stop the motion, else tell the stand to stop anyway; refused only
// when the stand is not connected); and the idle watch (idle_watch.hpp) that the stand
// stays still when nothing moves it. One motion at a time, none during a trial.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rig/control/config.hpp"
#include "rig/control/control_protocol.hpp"
#include "events.hpp"
#include "idle_watch.hpp"
#include "instruments.hpp"
#include "rig/daq/stand_motion.hpp"
#include "rig/db/records.hpp"
#include "storage.hpp"
#include "ticker.hpp"

namespace rig::rigd {

class TrialSession;

// A return already within this of its target does not move (one display digit).
inline constexpr double kAtTargetMm = 0.01;

class MotionSession {
 public:
  // References to the daemon's other objects, which outlive it.
  MotionSession(const control::Config& cfg, Instruments& instruments, Storage& storage, TrialSession& trials, Events& events,
                Ticker& ticker);

  // `{"cmd":"stand",...}`: the reply line. A stop is never refused (see abort()).
  std::string request(const control::StandRequest& r, const db::Caller& caller);
  // `{"cmd":"abort",...}` (and the browser's abort): the running trial is aborted; with
  // none, the motion is stopped, or the stand is told to stop anyway (refused only when the
  // stand is not connected or the stop could not be written). Never refused for its reason:
  // control characters in it are escaped, as it is logged, stored and printed.
  std::string abort(const control::AbortRequest& request, const db::Caller& caller);

  // Starts a move (a `rig stand` order, or the trial session's retreat with its trial's
  // zero offset and id): the stand's limits around it, then the motion. The reply line.
  std::string begin(const daq::MotionOrder& o, const daq::MotionWatch& w, const std::string& what,
                    double force_offset_n, db::Id retreat_of_trial);
  // The watches of a move: [safety]'s limits and timeouts, the tension limit given.
  daq::MotionWatch watch(double tension_limit_n) const;
  // After a trial, a connect, an abort: watch the stand until it has come to rest.
  void watch_to_rest() { idle_.arm(); }
  // SIGTERM/SIGINT: no more moves; the motion is dropped, and with `stop_stand` (no trial
  // ran, whose abort stopped it) the stand is told to stop.
  void shut_down(bool stop_stand);

  // The instruments' events while no trial runs (the daemon's wiring).
  void on_force(const common::ForceSample& raw);
  void on_position(const common::PositionSample& p);
  void on_fault(const std::string& what);
  void on_tick(std::int64_t now_ns);

  bool moving() const { return motion_.has_value(); }
  std::optional<std::string> moving_what() const;  // "jog -2.00 mm", "retreat after trial 7 to ..."
  const IdleWatch& idle_watch() const { return idle_; }

 private:
  struct ActiveMotion {
    std::uint64_t id = 0;
    std::string what;  // "jog -2.00 mm", "retreat after trial 7"
    daq::StandMotion motion;
    double force_offset_n = 0.0;  // subtracted from the raw force (a retreat: its trial's zero)
    db::Id retreat_of_trial = 0;  // 0: a `rig stand` command
  };
  std::string stand_stop(const db::Caller& caller);
  std::optional<std::string> not_ready_to_move() const;
  std::optional<daq::MotionOrder> order_for(const control::StandRequest& r, std::string& why, std::string& what) const;
  void feed(const std::function<void(daq::StandMotion&)>& event);
  void finish_if_done();
  void audit(const db::Caller& caller, const nlohmann::json& details);

  const control::Config& cfg_;
  Instruments& instruments_;
  Storage& storage_;
  TrialSession& trials_;
  Events& events_;
  Ticker& ticker_;
  std::optional<ActiveMotion> motion_;
  std::uint64_t next_motion_id_ = 1;
  IdleWatch idle_;
  bool stopping_ = false;
};

}  // namespace rig::rigd
