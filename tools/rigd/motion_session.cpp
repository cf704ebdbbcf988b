// The stand's motion outside a trial (motion_session.hpp). The motion itself is
// daq::StandMotion (pure, daq/include/rig/daq/stand_motion.hpp); here it is started, fed
// with the instruments' readings and ticks, and its end is logged and broadcast.
#include "motion_session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "json_line.hpp"
#include "rig/common/text.hpp"
#include "rig/common/time.hpp"
#include "stand_limits.hpp"
#include "trial_session.hpp"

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

MotionSession::MotionSession(const control::Config& cfg, Instruments& instruments, Storage& storage, TrialSession& trials,
                             Events& events, Ticker& ticker)
    : cfg_(cfg), instruments_(instruments), storage_(storage), trials_(trials), events_(events), ticker_(ticker) {}

std::optional<std::string> MotionSession::moving_what() const {
  if (!motion_) return std::nullopt;
  return motion_->what;
}

// Why the stand cannot move on a `rig stand` command now, if it cannot. The force is
// watched during the motion: the indicator must answer too.
std::optional<std::string> MotionSession::not_ready_to_move() const {
  if (stopping_) return "the daemon is stopping";
  if (auto id = trials_.running_id())
    return "trial " + std::to_string(*id) + " is running: use `rig abort` (or `rig stand stop`)";
  if (motion_) return "the stand is already moving (" + motion_->what + "): `rig stand stop` first";
  if (!instruments_.stand_answering(monotonic_ns_now())) {
    const auto& error = instruments_.stand_error();
    return "the stand is not connected or not answering" + (error.empty() ? std::string() : " (" + error + ")");
  }
  if (!instruments_.indicator_answering(monotonic_ns_now())) {
    const auto& error = instruments_.indicator_error();
    return "the indicator is not connected or silent (the force is watched while the stand moves)" +
           (error.empty() ? std::string() : " (" + error + ")");
  }
  return std::nullopt;
}

daq::MotionWatch MotionSession::watch(double tension_limit_n) const {
  daq::MotionWatch w;
  w.soft_lower_mm = cfg_.safety.soft_lower_mm;
  w.soft_upper_mm = cfg_.safety.soft_upper_mm;
  w.tension_limit_n = std::min(tension_limit_n, cfg_.safety.force_limit_n);  // [safety] over any method's
  w.compression_limit_n = cfg_.safety.zero_preload_limit_n;
  const double rate = instruments_.frame_rate_hz();
  // As a trial's (runner_config): several frame periods of silence, at least the configured timeout.
  w.indicator_timeout_ns = std::max<std::int64_t>(cfg_.safety.indicator_timeout_ms * 1'000'000LL,
                                                  rate > 0 ? static_cast<std::int64_t>(5e9 / rate) : 0);
  w.stand_timeout_ns = cfg_.safety.stand_timeout_ms * 1'000'000LL;
  return w;
}

// The order for a `rig stand` action; nullopt with `why` when there is nothing to do or it
// cannot be done (`why` empty: already there).
std::optional<daq::MotionOrder> MotionSession::order_for(const control::StandRequest& r, std::string& why,
                                                         std::string& what) const {
  const double travel_mm = instruments_.travel_mm();
  daq::MotionOrder o;
  o.speed_mm_min = kManualSpeedMmMin;
  char buf[120];
  switch (r.action) {
    case control::StandRequest::Action::up:
      o.up = true;
      if (std::abs(instruments_.force_n()) <= cfg_.safety.zero_preload_limit_n) o.speed_mm_min = kFreeUpSpeedMmMin;
      what = "up";
      break;
    case control::StandRequest::Action::down:
      o.up = false;
      what = "down";
      break;
    case control::StandRequest::Action::jog:
      o.up = r.jog_mm > 0;
      o.target_mm = travel_mm + r.jog_mm;
      std::snprintf(buf, sizeof buf, "jog %+.2f mm", r.jog_mm);
      what = buf;
      break;
    case control::StandRequest::Action::go_return: {
      const auto& contact = trials_.last_contact();
      if (!contact) {
        why = "no contact point known (no trial in this database found the soil): move the cone with "
              "`rig stand up` or `rig stand jog --mm X`";
        return std::nullopt;
      }
      const double target = contact->travel_mm + contact->return_height_mm;
      if (travel_mm >= target - kAtTargetMm) return std::nullopt;  // already above
      o.up = true;
      o.target_mm = target;
      std::snprintf(buf, sizeof buf, "return to %.2f mm (contact of trial %lld + %.1f mm)", target,
                    static_cast<long long>(contact->trial_id), contact->return_height_mm);
      what = buf;
      break;
    }
    case control::StandRequest::Action::stop:
      break;
  }
  if (r.speed_mm_min) o.speed_mm_min = *r.speed_mm_min;
  return o;
}

std::string MotionSession::request(const control::StandRequest& r, const db::Caller& caller) {
  if (r.action == control::StandRequest::Action::stop) return stand_stop(caller);
  if (auto why = not_ready_to_move()) return refusal(*why);
  std::string why, what;
  const auto order = order_for(r, why, what);
  if (!order && !why.empty()) return refusal(why);
  const double travel_mm = instruments_.travel_mm();
  if (!order)
    return json_line({{"ok", true}, {"motion_id", 0}, {"done", true}, {"end", "reached"},
                      {"reason", "already above the contact point"}, {"travel_mm", travel_mm},
                      {"moved_mm", 0.0}, {"force_n", instruments_.force_n()}});
  const daq::MotionWatch w = watch(common::TestMethod{}.force_limit_n);
  if (auto problem = daq::motion_problem(w, *order, travel_mm)) return refusal(*problem);
  audit(caller, {{"motion", what}, {"travel_mm", travel_mm}, {"speed_mm_min", order->speed_mm_min}});
  spdlog::info("stand: {} at {:.1f} mm/min from {:.2f} mm, by {} (uid {})", what, order->speed_mm_min, travel_mm,
               caller.user, caller.uid);
  return begin(*order, w, what, 0.0, 0);
}

// `rig stand stop`: during a trial it aborts the trial as `rig abort` does (whose retreat
// a second stop ends); a motion is stopped (the reply comes at once, its end is an event);
// with nothing moving the stand is told to stop anyway, as `rig abort` with no trial.
std::string MotionSession::stand_stop(const db::Caller& caller) {
  if (!trials_.running() && motion_) {
    const auto id = motion_->id;
    spdlog::warn("stand: {} stopped by {} (uid {})", motion_->what, caller.user, caller.uid);
    if (!motion_->retreat_of_trial) audit(caller, {{"motion", "stop"}, {"stopped", motion_->what}});
    feed([](daq::StandMotion& m) { m.stop("rig stand stop", monotonic_ns_now()); });
    return json_line({{"ok", true}, {"stopped", true}, {"motion_id", id}});
  }
  return abort(control::AbortRequest{"rig stand stop"}, caller);
}

std::string MotionSession::abort(const control::AbortRequest& request, const db::Caller& caller) {
  const control::AbortRequest a{common::escape_controls(request.reason)};
  if (trials_.running()) return trials_.abort(a, caller);
  // A motion outside a trial (`rig stand`, a retreat) is stopped and watched to rest.
  if (motion_) {
    spdlog::warn("abort with no trial running ({}): {} stopped", a.reason, motion_->what);
    feed([&a](daq::StandMotion& m) { m.stop(a.reason, monotonic_ns_now()); });
    return json_line({{"ok", true}, {"aborted", false}, {"stopped", true}});
  }
  // Nothing to abort, but the operator wants the crosshead stopped: stop it anyway.
  auto& stand = instruments_.stand();
  if (!stand.is_open()) return refusal("no trial is running and the stand is not connected: stop not sent");
  if (auto st = stand.stop_now(); !st) return refusal(st.error().message);
  idle_.arm();
  spdlog::warn("abort with no trial running ({}): stand told to stop", a.reason);
  return json_line({{"ok", true}, {"aborted", false}, {"stopped", true}});
}

std::string MotionSession::begin(const daq::MotionOrder& o, const daq::MotionWatch& w, const std::string& what,
                                 double force_offset_n, db::Id retreat_of_trial) {
  const auto now = monotonic_ns_now();
  const double travel_mm = instruments_.travel_mm();
  // The stand's own limits first (ESM303 `g`/`h`, sent in order before the move): the
  // range this move may use, then the trial's 2 mm margin (stand_limits_around).
  const double end_mm = o.target_mm.value_or(o.up ? w.soft_upper_mm : w.soft_lower_mm);
  const auto limits = stand_limits_around(std::min(travel_mm, end_mm), std::max(travel_mm, end_mm));
  instruments_.stand().set_limits(limits.lower_mm, limits.upper_mm);
  const std::uint64_t id = next_motion_id_++;
  motion_ = ActiveMotion{id, what, daq::StandMotion(w, o, travel_mm, now), force_offset_n, retreat_of_trial};
  idle_.off();  // the motion watches its own stop
  feed([now](daq::StandMotion& m) { m.start(now); });
  ticker_.start();
  return json_line({{"ok", true}, {"motion_id", id}, {"what", what}, {"speed_mm_min", o.speed_mm_min},
                    {"travel_mm", travel_mm}, {"target_mm", o.target_mm ? json(*o.target_mm) : json(nullptr)},
                    {"stand_limits_mm", {limits.lower_mm, limits.upper_mm}}, {"timeout_s", motion_->motion.deadline_s()}});
}

void MotionSession::shut_down(bool stop_stand) {
  stopping_ = true;
  if (stop_stand && instruments_.stand().is_open())
    (void)instruments_.stand().stop_now();  // a manual motion or a retreat too: no more motion while stopping
  motion_.reset();
}

void MotionSession::on_force(const common::ForceSample& raw) {
  if (!motion_) return;
  const double f = raw.force_n - motion_->force_offset_n;
  feed([&](daq::StandMotion& m) { m.on_force(f, raw.overload, raw.mono_ns); });
}

void MotionSession::on_position(const common::PositionSample& p) {
  if (motion_) feed([&p](daq::StandMotion& m) { m.on_position(p.travel_mm, p.mono_ns); });
  else if (idle_.on_position(p.travel_mm, p.mono_ns)) instruments_.stop_stand();
}

void MotionSession::on_fault(const std::string& what) {
  feed([&what](daq::StandMotion& m) { m.fault(what, monotonic_ns_now()); });
}

void MotionSession::on_tick(std::int64_t now_ns) {
  feed([now_ns](daq::StandMotion& m) { m.on_tick(now_ns); });
}

void MotionSession::feed(const std::function<void(daq::StandMotion&)>& event) {
  if (!motion_) return;
  event(motion_->motion);
  auto& stand = instruments_.stand();
  for (const auto& a : motion_->motion.take_actions()) {
    switch (a.kind) {
      case daq::ActionKind::stop: instruments_.stop_stand(); break;
      case daq::ActionKind::set_speed: stand.set_speed(a.speed_mm_min); break;
      case daq::ActionKind::move_up: stand.move_up(); break;
      case daq::ActionKind::move_down: stand.move_down(); break;
      case daq::ActionKind::zero_indicator: break;  // never asked by a motion
    }
  }
  finish_if_done();
}

void MotionSession::finish_if_done() {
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
  events_.publish(json_line(ev));
  motion_.reset();
  idle_.arm();  // the idle watch goes on: a stop lost after the rest is still seen
}

// The audit log keeps who moved the stand by hand (not the retreat: rigd's own). Not while
// the database fails or another connection holds its write lock: the entry would hold the
// event loop (the stop watch, the socket) for the busy timeout; the log line stays.
void MotionSession::audit(const db::Caller& caller, const json& details) {
  if (storage_.failing() || storage_.stalled()) {
    spdlog::warn("stand: audit entry not written (storage failing): {}", details.dump());
    return;
  }
  auto& store = storage_.store();
  try {
    const db::Caller own = store.caller();
    store.set_caller(caller);
    try {
      store.audit("stand", details.dump());
    } catch (...) {
      store.set_caller(own);
      throw;
    }
    store.set_caller(own);
  } catch (const std::exception& e) {
    spdlog::error("stand: audit entry not written: {}", e.what());
  }
}

}  // namespace rig::rigd
