#include "rig/daq/trial_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace rig::daq {

using common::Phase;

TrialRunner::TrialRunner(RunnerConfig cfg) : cfg_(std::move(cfg)) { common::validate(cfg_.method); }

double TrialRunner::depth_mm() const {
  return contact_found_ ? contact_travel_mm_ - last_travel_mm_ : 0.0;
}

void TrialRunner::enter(Phase p, std::int64_t now_ns) {
  phase_ = p;
  phase_start_ns_ = now_ns;
  phase_deadline_ns_ = 0;
  events_.push_back({now_ns, p});
  const auto& m = cfg_.method;
  switch (p) {
    case Phase::zeroing:
      zero_sum_n_ = 0.0;
      zero_count_ = 0;
      if (!cfg_.software_zero) push(ActionKind::zero_indicator);
      break;
    case Phase::approach:
      begin_approach(now_ns);
      break;
    case Phase::penetration:
      push(ActionKind::set_speed, m.penetration_speed_mm_min);
      push(ActionKind::move_down);
      arm_phase_deadline(m.penetration_depth_mm, m.penetration_speed_mm_min, now_ns);
      break;
    case Phase::hold:  // the stop was issued on reaching the depth
      last_stop_ns_ = now_ns;
      moved_last_reading_ = true;
      stationary_ = false;
      stationary_readings_ = 0;
      have_hold_travel_ = false;
      break;
    case Phase::extraction:
      push(ActionKind::set_speed, m.extraction_speed_mm_min);
      push(ActionKind::move_up);
      // From the depth reached up to the overtravel allowed above the contact point.
      arm_phase_deadline(std::max(depth_mm(), 0.0) + m.extraction_overtravel_mm, m.extraction_speed_mm_min, now_ns);
      break;
    case Phase::return_home:
      push(ActionKind::set_speed, m.return_speed_mm_min);
      push(ActionKind::move_up);
      // Extraction ends at or above the contact point: at most return_height_mm to go.
      arm_phase_deadline(m.return_height_mm, m.return_speed_mm_min, now_ns);
      break;
    case Phase::done:
      push(ActionKind::stop);
      outcome_ = Outcome::completed;
      break;
    case Phase::idle:
      break;
  }
}

// The approach, down until contact (on_force), in up to two parts: the method's
// fast_approach_mm at fast_approach_speed_mm_min, then the rest of max_approach_mm at
// approach_speed_mm_min. Each part has its own deadline (the second armed when it begins),
// so a stand that stalls in either aborts; a contact in either part ends the approach.
void TrialRunner::begin_approach(std::int64_t now_ns) {
  const auto& m = cfg_.method;
  approach_started_ = false;  // the travel at the first reading in this phase
  approach_travel_mm_ = 0.0;
  fast_part_ = m.fast_approach_mm > 0.0;
  const double speed = fast_part_ ? m.fast_approach_speed_mm_min : m.approach_speed_mm_min;
  push(ActionKind::set_speed, speed);
  push(ActionKind::move_down);
  arm_phase_deadline(fast_part_ ? m.fast_approach_mm : m.max_approach_mm, speed, now_ns);
}

// At fast_approach_mm of travel, down to the approach speed for the rest. The move command
// is repeated after the speed: the stand then runs at the new speed whether it applies a
// speed change at once or only with the next motion command.
void TrialRunner::end_fast_approach_when_covered(std::int64_t now_ns) {
  const auto& m = cfg_.method;
  if (!fast_part_ || approach_travel_mm_ < m.fast_approach_mm) return;
  fast_part_ = false;
  push(ActionKind::set_speed, m.approach_speed_mm_min);
  push(ActionKind::move_down);
  arm_phase_deadline(m.max_approach_mm - approach_travel_mm_, m.approach_speed_mm_min, now_ns);
}

void TrialRunner::arm_phase_deadline(double distance_mm, double speed_mm_min, std::int64_t now_ns) {
  phase_distance_mm_ = distance_mm;
  phase_speed_mm_min_ = speed_mm_min;
  phase_deadline_s_ = motion_time_bound_s(distance_mm, speed_mm_min);
  phase_deadline_ns_ = now_ns + static_cast<std::int64_t>(phase_deadline_s_ * 1e9);
}

void TrialRunner::check_phase_deadline(std::int64_t now_ns) {
  if (phase_deadline_ns_ == 0 || now_ns <= phase_deadline_ns_) return;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "%s did not end within %.1f s (%.1f x %.2f mm at %.1f mm/min + %.0f s): a lost move command "
                "or position report, or a stalled stand",
                std::string(common::to_string(phase_)).c_str(), phase_deadline_s_, kPhaseTimeFactor,
                phase_distance_mm_, phase_speed_mm_min_, kPhaseMarginNs * 1e-9);
  fail(buf, now_ns);
}

// In hold, until the crosshead is seen at rest: a stop whose effect the last travel
// reading does not show yet is sent again every kStopRepeatNs (a stop byte lost on the
// line would otherwise leave the cone driving down until the hold's 2 s abort).
void TrialRunner::repeat_stop_if_moving(std::int64_t now_ns) {
  if (phase_ != Phase::hold || stationary_ || !moved_last_reading_) return;
  if (now_ns - last_stop_ns_ < kStopRepeatNs) return;
  push(ActionKind::stop);
  last_stop_ns_ = now_ns;
}

void TrialRunner::start(std::int64_t now_ns) {
  last_force_ns_ = now_ns;
  last_position_ns_ = now_ns;
  // Nothing moves before the first command; make sure the stand is stopped.
  push(ActionKind::stop);
  if (cfg_.method.zero_indicator) enter(Phase::zeroing, now_ns);
  else enter(Phase::approach, now_ns);
}

void TrialRunner::fail(const std::string& reason, std::int64_t now_ns, bool instrument_fault) {
  if (finished()) return;
  instrument_fault_ = instrument_fault;
  // The stop goes out before anything else queued in this call.
  actions_.insert(actions_.begin(), Action{ActionKind::stop});
  outcome_ = Outcome::aborted;
  abort_reason_ = reason;
  events_.push_back({now_ns, Phase::done});
  phase_ = Phase::done;
}

void TrialRunner::abort(const std::string& reason, std::int64_t now_ns) { fail(reason, now_ns); }

void TrialRunner::on_fault(const std::string& what, std::int64_t now_ns) { fail(what, now_ns, true); }

void TrialRunner::on_force(const common::ForceSample& s) {
  if (finished() || phase_ == Phase::idle) return;
  last_force_ns_ = s.mono_ns;
  const auto& m = cfg_.method;
  // Safety first: an OL frame or a force above the limit stops everything.
  if (s.overload) {
    fail("indicator overload (OL frame)", s.mono_ns, true);
    return;
  }
  const double f = s.force_n - zero_offset_n_;
  last_force_n_ = f;
  if (std::abs(f) > m.force_limit_n) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "force %.1f N beyond the limit %.1f N", f, m.force_limit_n);
    fail(buf, s.mono_ns);
    return;
  }
  switch (phase_) {
    case Phase::zeroing:
      if (cfg_.software_zero) {
        zero_sum_n_ += s.force_n;
        if (++zero_count_ >= cfg_.software_zero_samples) finish_software_zero(s.mono_ns);
      }
      break;
    case Phase::approach:
      if (f >= m.contact_threshold_n) {
        // Contact: the travel at this frame's time, extrapolated from the last two readings
        // (the stand moves at a constant approach speed; without this the contact would lag
        // by up to one poll period, e.g. 120 mm/min x 20 ms = 0.04 mm).
        contact_found_ = true;
        contact_travel_mm_ = travel_estimate_at(s.mono_ns);
        contact_mono_ns_ = s.mono_ns;
        enter(Phase::penetration, s.mono_ns);
      }
      break;
    case Phase::extraction:
      // Clear when back at the contact point with the force settled at baseline.
      if (depth_mm() <= 0.0 && at_baseline(s.mono_ns, f)) {
        push(ActionKind::stop);
        enter(Phase::return_home, s.mono_ns);
      }
      break;
    default:
      break;
  }
}

// The baseline is a sustained state, not one sample: the soil still pulling at -0.4 N with
// one indicator step of noise has single readings inside a 0.2 N band long before it lets
// go. So the force's median over the last kBaselineWindowNs (forces taken back at or above
// the contact point) must be inside the band, and the window must be covered: its oldest
// sample at least kBaselineWindowNs old and kBaselineMinSamples in it.
bool TrialRunner::at_baseline(std::int64_t now_ns, double force_n) {
  baseline_window_.emplace_back(now_ns, force_n);
  while (baseline_window_.size() > 1 && now_ns - baseline_window_[1].first >= kBaselineWindowNs)
    baseline_window_.pop_front();
  if (now_ns - baseline_window_.front().first < kBaselineWindowNs) return false;
  if (baseline_window_.size() < static_cast<std::size_t>(kBaselineMinSamples)) return false;
  std::vector<double> forces;
  forces.reserve(baseline_window_.size());
  for (const auto& [t, f] : baseline_window_) forces.push_back(f);
  const auto mid = forces.begin() + static_cast<std::ptrdiff_t>(forces.size() / 2);
  std::nth_element(forces.begin(), mid, forces.end());
  double median = *mid;
  if (forces.size() % 2 == 0) median = 0.5 * (median + *std::max_element(forces.begin(), mid));
  return std::abs(median) <= cfg_.method.baseline_band_n;
}

void TrialRunner::finish_software_zero(std::int64_t now_ns) {
  const double mean_n = zero_sum_n_ / zero_count_;
  if (auto why = zero_preload_problem(mean_n, cfg_.zero_preload_limit_n)) {
    fail(*why, now_ns);
    return;
  }
  zero_offset_n_ = mean_n;
  enter(Phase::approach, now_ns);
}

void TrialRunner::check_travel_limits(std::int64_t now_ns) {
  if (last_travel_mm_ < cfg_.soft_lower_mm || last_travel_mm_ > cfg_.soft_upper_mm) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "travel %.2f mm outside the soft limits [%.2f, %.2f] mm", last_travel_mm_,
                  cfg_.soft_lower_mm, cfg_.soft_upper_mm);
    fail(buf, now_ns);
  }
}

double TrialRunner::travel_estimate_at(std::int64_t t_ns) const {
  if (!have_prev_position_ || last_position_ns_ <= prev_position_ns_) return last_travel_mm_;
  const std::int64_t period = last_position_ns_ - prev_position_ns_;
  // Extrapolate at most one poll period ahead: beyond that the reading is stale anyway.
  const std::int64_t ahead = std::clamp<std::int64_t>(t_ns - last_position_ns_, 0, period);
  return last_travel_mm_ + (last_travel_mm_ - prev_travel_mm_) * static_cast<double>(ahead) / static_cast<double>(period);
}

void TrialRunner::on_position(const common::PositionSample& p) {
  if (finished() || phase_ == Phase::idle) return;
  if (have_position_) {
    prev_position_ns_ = last_position_ns_;
    prev_travel_mm_ = last_travel_mm_;
    have_prev_position_ = true;
  }
  last_position_ns_ = p.mono_ns;
  last_travel_mm_ = p.travel_mm;
  have_position_ = true;
  check_travel_limits(p.mono_ns);
  if (finished()) return;
  advance_on_position(p.mono_ns);
}

void TrialRunner::advance_on_position(std::int64_t now_ns) {
  const auto& m = cfg_.method;
  switch (phase_) {
    case Phase::approach:
      if (!approach_started_) {
        approach_started_ = true;
        approach_start_travel_mm_ = last_travel_mm_;
      }
      approach_travel_mm_ = approach_start_travel_mm_ - last_travel_mm_;
      if (approach_travel_mm_ > m.max_approach_mm) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "no contact within %.1f mm of approach (threshold %.2f N)",
                      m.max_approach_mm, m.contact_threshold_n);
        fail(buf, now_ns);
        break;
      }
      end_fast_approach_when_covered(now_ns);
      break;
    case Phase::penetration: {
      const double d = depth_mm();
      if (d > max_depth_mm_) max_depth_mm_ = d;
      if (d >= m.penetration_depth_mm) {
        // Stop, and stay in `hold` until the crosshead has really stopped (and hold_s has
        // passed): the cone still goes down for the stop's latency, and the force keeps
        // rising until it does, so those samples belong to the compressive peak.
        push(ActionKind::stop);
        enter(Phase::hold, now_ns);
      }
      break;
    }
    case Phase::hold:
      moved_last_reading_ = !(have_hold_travel_ && std::abs(last_travel_mm_ - hold_travel_mm_) < kStationaryMm);
      if (!moved_last_reading_) {
        if (++stationary_readings_ >= 2) stationary_ = true;
      } else {
        stationary_readings_ = 0;
      }
      repeat_stop_if_moving(now_ns);
      hold_travel_mm_ = last_travel_mm_;
      have_hold_travel_ = true;
      {
        const double d = depth_mm();
        if (d > max_depth_mm_) max_depth_mm_ = d;
      }
      break;
    case Phase::extraction:
      if (depth_mm() <= -m.extraction_overtravel_mm) {
        // The force never returned to baseline within the allowed overtravel: the cone is
        // clear of the specimen; carry on (the curve shows it), the results are unaffected.
        push(ActionKind::stop);
        enter(Phase::return_home, now_ns);
      }
      break;
    case Phase::return_home:
      if (last_travel_mm_ >= contact_travel_mm_ + m.return_height_mm) enter(Phase::done, now_ns);
      break;
    default:
      break;
  }
}

void TrialRunner::on_zero_result(bool ok, const std::string& why, std::int64_t now_ns) {
  if (finished() || phase_ != Phase::zeroing || cfg_.software_zero) return;
  if (!ok) {
    fail("indicator zero failed: " + why, now_ns);
    return;
  }
  enter(Phase::approach, now_ns);
}

void TrialRunner::on_tick(std::int64_t now_ns) {
  if (finished() || phase_ == Phase::idle) return;
  if (now_ns - last_force_ns_ > cfg_.indicator_timeout_ns) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "no frame from the indicator for %.0f ms", (now_ns - last_force_ns_) * 1e-6);
    fail(buf, now_ns, true);
    return;
  }
  if (phase_ != Phase::zeroing && now_ns - last_position_ns_ > cfg_.stand_timeout_ns) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "no answer from the stand for %.0f ms", (now_ns - last_position_ns_) * 1e-6);
    fail(buf, now_ns, true);
    return;
  }
  if (phase_ == Phase::zeroing && now_ns - phase_start_ns_ > cfg_.zero_timeout_ns) {
    fail("indicator zero did not complete in time", now_ns);
    return;
  }
  check_phase_deadline(now_ns);
  if (finished()) return;
  repeat_stop_if_moving(now_ns);
  if (phase_ == Phase::hold) {
    const std::int64_t in_hold = now_ns - phase_start_ns_;
    if (stationary_ && in_hold >= static_cast<std::int64_t>(cfg_.method.hold_s * 1e9)) {
      enter(Phase::extraction, now_ns);
    } else if (!stationary_ && in_hold > kStopTimeoutNs) {
      fail("the stand did not stop at depth (travel still changing)", now_ns, true);
    }
  }
}

std::vector<Action> TrialRunner::take_actions() { return std::exchange(actions_, {}); }
std::vector<common::PhaseEvent> TrialRunner::take_phase_events() { return std::exchange(events_, {}); }

std::optional<std::string> frame_rate_problem(double rate, const common::TestMethod& m) {
  const double need = m.required_sample_rate_hz();
  if (rate >= need) return std::nullopt;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "the indicator sends %.1f frames/s but method %s needs at least %.1f (one sample per %.2f mm "
                "at %.0f mm/min): set the transmit interval (CI-600A menu 2202) to 0 or 1 and check the "
                "baud rate (menu 2203) and the A/D rate (menu 2102)",
                rate, m.name.c_str(), need, 1.0 / m.min_samples_per_mm, m.penetration_speed_mm_min);
  return std::string(buf);
}

std::optional<std::string> stand_poll_problem(double poll_interval_ms, const common::TestMethod& m) {
  const double fastest = std::max({m.approach_speed_mm_min, m.penetration_speed_mm_min, m.extraction_speed_mm_min,
                                   m.return_speed_mm_min, m.fast_approach_mm > 0.0 ? m.fast_approach_speed_mm_min : 0.0});
  const double per_poll_mm = fastest / 60'000.0 * poll_interval_ms;
  if (per_poll_mm <= kMaxTravelPerPollMm) return std::nullopt;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the stand is polled every %.0f ms but method %s moves at up to %.0f mm/min: %.2f mm between two "
                "travel readings, more than the %.2f mm the depth and travel-limit checks allow; set [stand] "
                "poll_interval_ms to %.0f or less",
                poll_interval_ms, m.name.c_str(), fastest, per_poll_mm, kMaxTravelPerPollMm,
                std::floor(kMaxTravelPerPollMm / fastest * 60'000.0));
  return std::string(buf);
}

std::chrono::milliseconds travel_poll_interval(std::chrono::milliseconds configured, double speed_mm_min) {
  if (!(speed_mm_min > 0.0)) return configured;
  const double per_digit_ms = kTravelDigitMm / speed_mm_min * 60'000.0;
  const auto ms = static_cast<std::int64_t>(std::floor(std::min(per_digit_ms, double(kSlowPollMaxMs))));
  return std::chrono::milliseconds(std::max<std::int64_t>(configured.count(), ms));
}

std::optional<std::string> zero_preload_problem(double force_n, double limit_n) {
  if (std::abs(force_n) <= limit_n) return std::nullopt;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "zero refused: the indicator reads %.1f N before zeroing, above the %.1f N a clear cone may "
                "show ([safety] zero_preload_limit_n): the cone is probably still in the soil (after a crash "
                "or an abort); move it up clear of the specimen (`rig stand return` or `rig stand up`, or "
                "`rig abort` if a trial still runs) and start again",
                force_n, limit_n);
  return std::string(buf);
}

}  // namespace rig::daq
