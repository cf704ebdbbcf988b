#include "rig/daq/stand_motion.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace rig::daq {

StandMotion::StandMotion(MotionWatch watch, MotionOrder order, double travel_mm, std::int64_t now_ns)
    : watch_(watch), order_(order), start_travel_mm_(travel_mm), travel_mm_(travel_mm),
      last_position_ns_(now_ns), last_force_ns_(now_ns) {}

// The time bound: a target move as a trial's phase (1.5 x distance / speed + 2 s, a lost
// move command or a stalled stand); a continuous move kContinuousMotionNs.
void StandMotion::start(std::int64_t now_ns) {
  actions_.push_back({ActionKind::set_speed, order_.speed_mm_min});
  actions_.push_back({order_.up ? ActionKind::move_up : ActionKind::move_down});
  if (order_.target_mm) {
    deadline_s_ = motion_time_bound_s(std::abs(*order_.target_mm - start_travel_mm_), order_.speed_mm_min);
  } else {
    deadline_s_ = kContinuousMotionNs * 1e-9;
  }
  deadline_ns_ = now_ns + static_cast<std::int64_t>(deadline_s_ * 1e9);
}

void StandMotion::begin_stop(MotionEnd end, const std::string& why, std::int64_t now_ns) {
  if (state_ != MotionState::moving) return;
  actions_.insert(actions_.begin(), Action{ActionKind::stop});
  state_ = MotionState::stopping;
  end_ = end;
  reason_ = why;
  last_stop_ns_ = stop_started_ns_ = now_ns;
  have_stop_ref_ = false;
  moved_last_reading_ = true;
  stationary_readings_ = 0;
}

void StandMotion::stop(const std::string& why, std::int64_t now_ns) { begin_stop(MotionEnd::stopped, why, now_ns); }

void StandMotion::fault(const std::string& why, std::int64_t now_ns) { begin_stop(MotionEnd::fault, why, now_ns); }

void StandMotion::finish(std::int64_t) { state_ = MotionState::done; }

void StandMotion::check_travel(std::int64_t now_ns) {
  char buf[160];
  if (order_.target_mm && (order_.up ? travel_mm_ >= *order_.target_mm : travel_mm_ <= *order_.target_mm)) {
    std::snprintf(buf, sizeof buf, "at the target %.2f mm", *order_.target_mm);
    return begin_stop(MotionEnd::reached, buf, now_ns);
  }
  const bool beyond = order_.up ? travel_mm_ >= watch_.soft_upper_mm : travel_mm_ <= watch_.soft_lower_mm;
  if (!beyond) return;
  std::snprintf(buf, sizeof buf, "travel %.2f mm at the soft %s limit %.2f mm", travel_mm_, order_.up ? "upper" : "lower",
                order_.up ? watch_.soft_upper_mm : watch_.soft_lower_mm);
  begin_stop(order_.target_mm ? MotionEnd::fault : MotionEnd::reached, buf, now_ns);
}

void StandMotion::on_position(double travel_mm, std::int64_t now_ns) {
  if (done()) return;
  travel_mm_ = travel_mm;
  last_position_ns_ = now_ns;
  if (state_ == MotionState::moving) return check_travel(now_ns);
  // Stopping: at rest once two readings in a row have not moved.
  moved_last_reading_ = !(have_stop_ref_ && std::abs(travel_mm - stop_ref_mm_) < kStationaryMm);
  stationary_readings_ = moved_last_reading_ ? 0 : stationary_readings_ + 1;
  stop_ref_mm_ = travel_mm;
  have_stop_ref_ = true;
  if (stationary_readings_ >= 2) finish(now_ns);
}

void StandMotion::on_force(double force_n, bool overload, std::int64_t now_ns) {
  if (done()) return;
  force_n_ = force_n;
  last_force_ns_ = now_ns;
  if (state_ != MotionState::moving) return;
  char buf[160];
  if (overload) return begin_stop(MotionEnd::fault, "indicator overload (OL frame)", now_ns);
  if (order_.up && force_n < -watch_.tension_limit_n) {
    std::snprintf(buf, sizeof buf, "tension %.1f N beyond the limit %.1f N moving up", -force_n, watch_.tension_limit_n);
    return begin_stop(MotionEnd::fault, buf, now_ns);
  }
  if (!order_.up && force_n > watch_.compression_limit_n) {
    std::snprintf(buf, sizeof buf,
                  "force %.1f N beyond the %.1f N allowed moving down (the cone meets the specimen: "
                  "[safety] zero_preload_limit_n)",
                  force_n, watch_.compression_limit_n);
    return begin_stop(MotionEnd::fault, buf, now_ns);
  }
}

void StandMotion::on_tick(std::int64_t now_ns) {
  if (done()) return;
  char buf[200];
  if (state_ == MotionState::stopping) {
    // No reading shows the stop's effect: send it again (a stop byte lost on the line).
    if (moved_last_reading_ && now_ns - last_stop_ns_ >= kStopRepeatNs) {
      actions_.push_back({ActionKind::stop});
      last_stop_ns_ = now_ns;
    }
    // A stand that does not answer cannot confirm the rest: the stop went out, end there.
    if (now_ns - last_position_ns_ > watch_.stand_timeout_ns) {
      if (end_ != MotionEnd::fault) {
        end_ = MotionEnd::fault;
        reason_ += "; then no answer from the stand: rest not confirmed";
      }
      return finish(now_ns);
    }
    if (now_ns - stop_started_ns_ > kStopTimeoutNs) {
      end_ = MotionEnd::fault;
      reason_ += "; the stand did not stop (travel still changing 2 s after the stop)";
      return finish(now_ns);
    }
    return;
  }
  if (now_ns - last_position_ns_ > watch_.stand_timeout_ns) {
    std::snprintf(buf, sizeof buf, "no answer from the stand for %.0f ms", (now_ns - last_position_ns_) * 1e-6);
    return begin_stop(MotionEnd::fault, buf, now_ns);
  }
  if (now_ns - last_force_ns_ > watch_.indicator_timeout_ns) {
    std::snprintf(buf, sizeof buf, "no frame from the indicator for %.0f ms", (now_ns - last_force_ns_) * 1e-6);
    return begin_stop(MotionEnd::fault, buf, now_ns);
  }
  if (now_ns > deadline_ns_) {
    if (!order_.target_mm) {
      std::snprintf(buf, sizeof buf, "a continuous move ends after %.0f s", deadline_s_);
      return begin_stop(MotionEnd::reached, buf, now_ns);
    }
    std::snprintf(buf, sizeof buf,
                  "the move did not reach %.2f mm within %.1f s: a lost move command or position report, or a "
                  "stalled stand",
                  *order_.target_mm, deadline_s_);
    begin_stop(MotionEnd::fault, buf, now_ns);
  }
}

std::vector<Action> StandMotion::take_actions() { return std::exchange(actions_, {}); }

std::optional<std::string> motion_problem(const MotionWatch& w, const MotionOrder& o, double travel_mm) {
  char buf[240];
  if (!(o.speed_mm_min >= 0.5 && o.speed_mm_min <= kMaxManualSpeedMmMin)) {
    std::snprintf(buf, sizeof buf, "speed %.1f mm/min outside 0.5..%.0f mm/min", o.speed_mm_min, kMaxManualSpeedMmMin);
    return std::string(buf);
  }
  if (o.target_mm && (*o.target_mm < w.soft_lower_mm || *o.target_mm > w.soft_upper_mm)) {
    std::snprintf(buf, sizeof buf, "target travel %.2f mm outside the soft limits [%.2f, %.2f] mm ([safety])",
                  *o.target_mm, w.soft_lower_mm, w.soft_upper_mm);
    return std::string(buf);
  }
  const bool at_limit = o.up ? travel_mm >= w.soft_upper_mm : travel_mm <= w.soft_lower_mm;
  if (at_limit) {
    std::snprintf(buf, sizeof buf, "travel %.2f mm is at the soft %s limit %.2f mm: cannot move further %s",
                  travel_mm, o.up ? "upper" : "lower", o.up ? w.soft_upper_mm : w.soft_lower_mm, o.up ? "up" : "down");
    return std::string(buf);
  }
  return std::nullopt;
}

std::optional<std::string> below_contact_problem(double travel_mm, std::optional<double> contact_travel_mm) {
  if (!contact_travel_mm || travel_mm >= *contact_travel_mm - kBelowContactToleranceMm) return std::nullopt;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "start refused: the cone is at travel %.2f mm, %.2f mm below the last trial's contact point "
                "(%.2f mm): it may be in the soil; run `rig stand return` to bring it back above the contact",
                travel_mm, *contact_travel_mm - travel_mm, *contact_travel_mm);
  return std::string(buf);
}

}  // namespace rig::daq
