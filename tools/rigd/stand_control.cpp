// rigd moving the stand outside a trial: `rig stand up|down|stop|jog|return` and the
// retreat above the contact point after an aborted trial. The motion itself is
// daq::StandMotion (pure, daq/include/rig/daq/stand_motion.hpp); here it is started,
// fed with the instruments' readings and ticks, and its end is logged and broadcast.
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/time.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using json = nlohmann::json;

namespace {
// Manual moves default to the paper methods' approach speed (20 mm/min, method.hpp): the
// speed the protocol already uses with the cone near the soil; a 0.01 mm display digit is
// 30 ms of it and one 20 ms stand poll 0.007 mm, so a jog stops within a few hundredths.
constexpr double kManualSpeedMmMin = 20.0;
// `rig stand up` with a free cone (the force within [safety] zero_preload_limit_n): 5 x
// faster, for parking; a loaded cone (in the soil) goes up at kManualSpeedMmMin.
constexpr double kFreeUpSpeedMmMin = 100.0;
// A return already within this of its target does not move (one display digit).
constexpr double kAtTargetMm = 0.01;

const char* end_name(daq::MotionEnd e) {
  switch (e) {
    case daq::MotionEnd::reached: return "reached";
    case daq::MotionEnd::stopped: return "stopped";
    case daq::MotionEnd::fault: return "fault";
    case daq::MotionEnd::none: break;
  }
  return "none";
}
}  // namespace

// Why the stand cannot move on a `rig stand` command now, if it cannot. The force is
// watched during the motion: the indicator must answer too.
std::optional<std::string> Daemon::not_ready_to_move() const {
  if (stopping_) return "the daemon is stopping";
  if (trial_) return "trial " + std::to_string(trial_->id) + " is running: use `rig abort` (or `rig stand stop`)";
  if (motion_) return "the stand is already moving (" + motion_->what + "): `rig stand stop` first";
  if (!stand_->is_open() || !have_travel_ || monotonic_ns_now() - last_position_mono_ns_ > 1'000'000'000)
    return "the stand is not connected or not answering" + (stand_error_.empty() ? std::string() : " (" + stand_error_ + ")");
  if (!indicator_->is_open() || frame_times_.empty() || monotonic_ns_now() - frame_times_.back() > 1'000'000'000)
    return "the indicator is not connected or silent (the force is watched while the stand moves)" +
           (indicator_error_.empty() ? std::string() : " (" + indicator_error_ + ")");
  return std::nullopt;
}

daq::MotionWatch Daemon::motion_watch(double tension_limit_n) const {
  daq::MotionWatch w;
  w.soft_lower_mm = cfg_.safety.soft_lower_mm;
  w.soft_upper_mm = cfg_.safety.soft_upper_mm;
  w.tension_limit_n = std::min(tension_limit_n, cfg_.safety.force_limit_n);  // [safety] over any method's
  w.compression_limit_n = cfg_.safety.zero_preload_limit_n;
  const double rate = frame_rate_hz();
  // As a trial's (runner_config): several frame periods of silence, at least the configured timeout.
  w.indicator_timeout_ns = std::max<std::int64_t>(cfg_.safety.indicator_timeout_ms * 1'000'000LL,
                                                  rate > 0 ? static_cast<std::int64_t>(5e9 / rate) : 0);
  w.stand_timeout_ns = cfg_.safety.stand_timeout_ms * 1'000'000LL;
  return w;
}

// The order for a `rig stand` action; nullopt with `why` when there is nothing to do or it
// cannot be done (`why` empty: already there).
std::optional<daq::MotionOrder> Daemon::order_for(const StandRequest& r, std::string& why, std::string& what) const {
  daq::MotionOrder o;
  o.speed_mm_min = kManualSpeedMmMin;
  char buf[120];
  switch (r.action) {
    case StandRequest::Action::up:
      o.up = true;
      if (std::abs(last_force_n_) <= cfg_.safety.zero_preload_limit_n) o.speed_mm_min = kFreeUpSpeedMmMin;
      what = "up";
      break;
    case StandRequest::Action::down:
      o.up = false;
      what = "down";
      break;
    case StandRequest::Action::jog:
      o.up = r.jog_mm > 0;
      o.target_mm = last_travel_mm_ + r.jog_mm;
      std::snprintf(buf, sizeof buf, "jog %+.2f mm", r.jog_mm);
      what = buf;
      break;
    case StandRequest::Action::go_return: {
      if (!last_contact_) {
        why = "no contact point known (no trial in this database found the soil): move the cone with "
              "`rig stand up` or `rig stand jog --mm X`";
        return std::nullopt;
      }
      const double target = last_contact_->travel_mm + last_contact_->return_height_mm;
      if (last_travel_mm_ >= target - kAtTargetMm) return std::nullopt;  // already above
      o.up = true;
      o.target_mm = target;
      std::snprintf(buf, sizeof buf, "return to %.2f mm (contact of trial %lld + %.1f mm)", target,
                    static_cast<long long>(last_contact_->trial_id), last_contact_->return_height_mm);
      what = buf;
      break;
    }
    case StandRequest::Action::stop:
      break;
  }
  if (r.speed_mm_min) o.speed_mm_min = *r.speed_mm_min;
  return o;
}

std::string Daemon::stand_request(const StandRequest& r, const db::Caller& caller) {
  if (r.action == StandRequest::Action::stop) return stand_stop(caller);
  if (auto why = not_ready_to_move()) return refusal(*why);
  std::string why, what;
  const auto order = order_for(r, why, what);
  if (!order && !why.empty()) return refusal(why);
  if (!order)
    return json_line({{"ok", true}, {"motion_id", 0}, {"done", true}, {"end", "reached"},
                      {"reason", "already above the contact point"}, {"travel_mm", last_travel_mm_},
                      {"moved_mm", 0.0}, {"force_n", last_force_n_}});
  const daq::MotionWatch watch = motion_watch(common::TestMethod{}.force_limit_n);
  if (auto problem = daq::motion_problem(watch, *order, last_travel_mm_)) return refusal(*problem);
  audit_stand(caller, {{"motion", what}, {"travel_mm", last_travel_mm_}, {"speed_mm_min", order->speed_mm_min}});
  spdlog::info("stand: {} at {:.1f} mm/min from {:.2f} mm, by {} (uid {})", what, order->speed_mm_min, last_travel_mm_,
               caller.user, caller.uid);
  return begin_motion(*order, watch, what, 0.0, 0);
}

// `rig stand stop`: during a trial it aborts the trial as `rig abort` does (whose retreat
// a second stop ends); a motion is stopped (the reply comes at once, its end is an event);
// with nothing moving the stand is told to stop anyway, as `rig abort` with no trial.
std::string Daemon::stand_stop(const db::Caller& caller) {
  if (trial_) return abort_trial(AbortRequest{"rig stand stop"}, caller);
  if (motion_) {
    const auto id = motion_->id;
    spdlog::warn("stand: {} stopped by {} (uid {})", motion_->what, caller.user, caller.uid);
    if (!motion_->retreat_of_trial) audit_stand(caller, {{"motion", "stop"}, {"stopped", motion_->what}});
    feed_motion([](daq::StandMotion& m) { m.stop("rig stand stop", monotonic_ns_now()); });
    return json_line({{"ok", true}, {"stopped", true}, {"motion_id", id}});
  }
  return abort_trial(AbortRequest{"rig stand stop"}, caller);
}

std::string Daemon::begin_motion(const daq::MotionOrder& o, const daq::MotionWatch& w, const std::string& what,
                                 double force_offset_n, db::Id retreat_of_trial) {
  const auto now = monotonic_ns_now();
  // The stand's own limits first (ESM303 `g`/`h`, sent in order before the move): the
  // range this move may use, then the trial's 2 mm margin (stand_limits_around).
  const double end_mm = o.target_mm.value_or(o.up ? w.soft_upper_mm : w.soft_lower_mm);
  const auto limits = stand_limits_around(std::min(last_travel_mm_, end_mm), std::max(last_travel_mm_, end_mm));
  stand_->set_limits(limits.lower_mm, limits.upper_mm);
  const std::uint64_t id = next_motion_id_++;
  motion_ = ActiveMotion{id, what, daq::StandMotion(w, o, last_travel_mm_, now), force_offset_n, retreat_of_trial};
  confirm_stop_ = false;  // the motion watches its own stop
  idle_have_ref_ = false;
  feed_motion([now](daq::StandMotion& m) { m.start(now); });
  schedule_tick();
  return json_line({{"ok", true}, {"motion_id", id}, {"what", what}, {"speed_mm_min", o.speed_mm_min},
                    {"travel_mm", last_travel_mm_}, {"target_mm", o.target_mm ? json(*o.target_mm) : json(nullptr)},
                    {"stand_limits_mm", {limits.lower_mm, limits.upper_mm}}, {"timeout_s", motion_->motion.deadline_s()}});
}

void Daemon::feed_motion(const std::function<void(daq::StandMotion&)>& event) {
  if (!motion_) return;
  event(motion_->motion);
  for (const auto& a : motion_->motion.take_actions()) {
    switch (a.kind) {
      case daq::ActionKind::stop:
        if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
        break;
      case daq::ActionKind::set_speed: stand_->set_speed(a.speed_mm_min); break;
      case daq::ActionKind::move_up: stand_->move_up(); break;
      case daq::ActionKind::move_down: stand_->move_down(); break;
      case daq::ActionKind::zero_indicator: break;  // never asked by a motion
    }
  }
  finish_motion_if_done();
}

void Daemon::finish_motion_if_done() {
  if (!motion_ || !motion_->motion.done()) return;
  const auto& m = motion_->motion;
  const bool fault = m.end() == daq::MotionEnd::fault;
  const std::string who = motion_->retreat_of_trial ? "trial " + std::to_string(motion_->retreat_of_trial) + ": " : "";
  if (fault)
    spdlog::error("{}stand: {} ended: {}; travel {:.2f} mm ({:+.2f} mm), force {:.2f} N", who, motion_->what, m.reason(),
                  m.travel_mm(), m.moved_mm(), m.force_n());
  else
    spdlog::info("{}stand: {} {} ({}); travel {:.2f} mm ({:+.2f} mm), force {:.2f} N", who, motion_->what,
                 end_name(m.end()), m.reason(), m.travel_mm(), m.moved_mm(), m.force_n());
  json ev{{"event", "stand"}, {"motion_id", motion_->id}, {"what", motion_->what}, {"done", true},
          {"end", end_name(m.end())}, {"reason", m.reason()}, {"travel_mm", m.travel_mm()},
          {"moved_mm", m.moved_mm()}, {"force_n", m.force_n()}};
  if (motion_->retreat_of_trial) ev["trial_id"] = motion_->retreat_of_trial;
  publish(json_line(ev));
  motion_.reset();
  arm_stop_confirmation();  // the idle watch goes on: a stop lost after the rest is still seen
}

// After an abort the cone goes back above the contact point (contact + the method's
// return_height_mm) at the method's approach speed, as a motion with every watch, unless
// the abort was an instrument fault (TrialRunner::retreat_wanted) or the daemon stops.
// Not stored with the trial (its end is already written): logged, and broadcast as a
// "stand" event with the trial's id.
void Daemon::retreat_after_abort(const daq::TrialRunner& r, db::Id trial_id) {
  if (!r.retreat_wanted()) {
    spdlog::info("trial {}: no retreat ({})", trial_id,
                 r.contact_found() ? "an instrument fault: motion only stopped" : "no contact: the cone is clear");
    return;
  }
  if (stopping_ || !stand_->is_open()) return;
  const auto& method = r.config().method;
  daq::MotionOrder o;
  o.up = true;
  o.speed_mm_min = method.approach_speed_mm_min;
  o.target_mm = std::min(r.contact_travel_mm() + method.return_height_mm, cfg_.safety.soft_upper_mm);
  if (last_travel_mm_ >= *o.target_mm - kAtTargetMm) return;
  const daq::MotionWatch w = motion_watch(method.force_limit_n);
  if (auto problem = daq::motion_problem(w, o, last_travel_mm_)) {
    spdlog::error("trial {}: no retreat: {}", trial_id, *problem);
    return;
  }
  char what[120];
  std::snprintf(what, sizeof what, "retreat after trial %lld to %.2f mm", static_cast<long long>(trial_id), *o.target_mm);
  spdlog::warn("trial {}: retreating above the contact point ({:.2f} mm) to {:.2f} mm at {:.1f} mm/min from {:.2f} mm",
               trial_id, r.contact_travel_mm(), *o.target_mm, o.speed_mm_min, last_travel_mm_);
  begin_motion(o, w, what, r.zero_offset_n(), trial_id);
}

// At start-up: the newest trial with a contact point, for the below-contact refusal and
// `rig stand return` after a restart.
void Daemon::load_last_contact() {
  try {
    std::optional<db::TrialRecord> newest;
    for (auto& t : store_->list_trials())
      if (t.contact_travel_mm && (!newest || t.id > newest->id)) newest = t;
    if (!newest) return;
    LastContact c{newest->id, *newest->contact_travel_mm, common::TestMethod{}.return_height_mm};
    if (auto m = common::find_builtin_method(newest->method_name)) c.return_height_mm = m->return_height_mm;
    else if (auto rec = store_->find_method(newest->method_name)) c.return_height_mm = rec->method.return_height_mm;
    last_contact_ = c;
    spdlog::info("last contact point: trial {} at {:.2f} mm", c.trial_id, c.travel_mm);
  } catch (const std::exception& e) {
    spdlog::error("last contact point not read: {}", e.what());
  }
}

// The audit log keeps who moved the stand by hand (not the retreat: rigd's own). Not while
// the database fails or another connection holds its write lock: the entry would hold the
// event loop (the stop watch, the socket) for the busy timeout; the log line stays.
void Daemon::audit_stand(const db::Caller& caller, const json& details) {
  if (writer_->failing() || storage_stalled()) {
    spdlog::warn("stand: audit entry not written (storage failing): {}", details.dump());
    return;
  }
  try {
    const db::Caller own = store_->caller();
    store_->set_caller(caller);
    try {
      store_->audit("stand", details.dump());
    } catch (...) {
      store_->set_caller(own);
      throw;
    }
    store_->set_caller(own);
  } catch (const std::exception& e) {
    spdlog::error("stand: audit entry not written: {}", e.what());
  }
}

}  // namespace rig::rigd
