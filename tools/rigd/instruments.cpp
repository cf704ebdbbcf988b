// rigd and its two instruments: connecting (and reconnecting), the samples they send,
// their faults, and the watch that the stand has stopped when no trial runs.
#include <spdlog/spdlog.h>

#include <cmath>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/time.hpp"
#include "rig/daq/errors.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using common::unix_ns_now;

// Opens whichever instrument is not open, and comes back after the reconnect interval. A
// failure to open is logged when its message changes, not on every attempt.
void Daemon::try_connect() {
  if (stopping_) return;
  if (!indicator_->is_open()) connect_indicator();
  if (!stand_->is_open()) connect_stand();
  schedule_reconnect();
}

void Daemon::connect_indicator() {
  auto st = indicator_->open();
  if (st) {
    indicator_connected_ = true;
    indicator_error_.clear();
    frame_times_.clear();
    spdlog::info("indicator connected on {}", cfg_.indicator.port);
  } else if (st.error().message != indicator_error_) {
    indicator_error_ = st.error().message;
    spdlog::warn("indicator: {}", indicator_error_);
  }
}

common::Status Daemon::connect_stand() {
  auto st = stand_->open();
  if (st) {
    stand_connected_ = true;
    stand_error_.clear();
    // Whatever the stand was doing before we came up (a crash mid-trial), stop it.
    if (auto s = stand_->stop_now(); !s) spdlog::error("stand: stop on connect failed: {}", s.error().message);
    stand_->start_polling();
    if (!trial_) arm_stop_confirmation();
    spdlog::info("stand connected on {} (told to stop)", cfg_.stand.port);
  } else if (st.error().message != stand_error_) {
    stand_error_ = st.error().message;
    spdlog::warn("stand: {}", stand_error_);
  }
  return st;
}

double Daemon::frame_rate_hz() const {
  if (frame_times_.size() < 2) return 0.0;
  const double span_s = (frame_times_.back() - frame_times_.front()) * 1e-9;
  // Not enough history yet for a rate over the window: report nothing rather than a guess.
  if (span_s < 0.5 * cfg_.frame_rate_window_ms * 1e-3) return 0.0;
  return (frame_times_.size() - 1) / span_s;
}

void Daemon::on_force(const common::ForceSample& raw) {
  tick_if_due(monotonic_ns_now());  // as if the tick timer had fired just before this frame
  frame_times_.push_back(raw.mono_ns);
  const std::int64_t window = static_cast<std::int64_t>(cfg_.frame_rate_window_ms) * 1'000'000;
  while (!frame_times_.empty() && raw.mono_ns - frame_times_.front() > window) frame_times_.pop_front();
  if (!trial_) {
    last_force_n_ = raw.force_n;
    if (motion_) {
      const double f = raw.force_n - motion_->force_offset_n;
      feed_motion([&](daq::StandMotion& m) { m.on_force(f, raw.overload, raw.mono_ns); });
    }
    return;
  }
  // Not feed_runner: the live line goes out between the actions and the end of the trial,
  // so a subscriber sees the sample that ended a trial before "finished".
  auto& t = *trial_;
  t.runner.on_force(raw);
  common::ForceSample s = raw;
  s.force_n = raw.force_n - t.runner.zero_offset_n();  // stored after the (software) zero
  last_force_n_ = s.force_n;
  t.peaks.add(t.runner.phase(), s.force_n);
  writer_->enqueue(t.id, s, raw.mono_ns);
  ++t.n_force;
  web_point(s.mono_ns, s.force_n);
  execute_actions();
  // Live stream, at most 20 lines/s, for `rig run`.
  if (s.mono_ns - t.last_live_ns >= 50'000'000 && (control_.subscriber_count() > 0 || (web_ && web_->live_clients() > 0))) {
    t.last_live_ns = s.mono_ns;
    publish(live_sample_event(t, s));
  }
  finish_trial_if_done();
}

void Daemon::on_position(const common::PositionSample& p) {
  last_travel_mm_ = p.travel_mm;
  have_travel_ = true;
  stand_error_.clear();  // it answers again
  last_position_mono_ns_ = p.mono_ns;
  if (!trial_) {
    if (motion_) feed_motion([&p](daq::StandMotion& m) { m.on_position(p.travel_mm, p.mono_ns); });
    else if (confirm_stop_) confirm_stopped(p);
    else watch_idle_motion(p);
    return;
  }
  idle_have_ref_ = false;
  feed_runner([this, &p](daq::TrialRunner& r) {
    r.on_position(p);
    writer_->enqueue(trial_->id, p, p.mono_ns);
    ++trial_->n_position;
  });
}

// After a trial ends, when the stand connects, after `rig abort` and whenever the stand
// moves with no trial running (watch_idle_motion: its own keypad, a stop that was lost),
// rigd watches the travel until the crosshead has been at rest for kRestNs, and repeats the
// stop while it still moves. A stop sent while the stand did not listen (a mute stand, a
// cable that came back) is otherwise lost and the cone keeps driving into the specimen
// (tests/reliability, SerialChaos "mute stand"). One display digit (0.01 mm) of change
// counts as motion.
void Daemon::arm_stop_confirmation() {
  confirm_stop_ = true;
  confirm_have_ref_ = false;
  confirm_resends_ = 0;
  idle_have_ref_ = false;
}

namespace {
// Travel that changes by 0.01 mm or more between two polls is motion: one definition for
// the idle watch and the stop confirmation.
constexpr double kMovedMm = 0.01;
}  // namespace

// No trial, no watch armed: the crosshead should not move at all. Travel that changes by a
// display digit between two polls is motion nobody here commanded: stop it and watch it.
void Daemon::watch_idle_motion(const common::PositionSample& p) {
  if (idle_have_ref_ && std::abs(p.travel_mm - idle_ref_mm_) >= kMovedMm) {
    spdlog::warn("stand: moving ({:.2f} -> {:.2f} mm) with no trial running: stopping it", idle_ref_mm_, p.travel_mm);
    if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
    arm_stop_confirmation();
    return;
  }
  idle_have_ref_ = true;
  idle_ref_mm_ = p.travel_mm;
}

void Daemon::confirm_stopped(const common::PositionSample& p) {
  constexpr std::int64_t kRestNs = 1'500'000'000, kResendNs = 200'000'000;
  if (!confirm_have_ref_) {
    confirm_have_ref_ = true;
    confirm_ref_mm_ = p.travel_mm;
    confirm_ref_ns_ = p.mono_ns;
    return;
  }
  if (std::abs(p.travel_mm - confirm_ref_mm_) >= kMovedMm) {
    if (p.mono_ns - confirm_last_stop_ns_ >= kResendNs) {
      confirm_last_stop_ns_ = p.mono_ns;
      ++confirm_resends_;
      spdlog::warn("stand: still moving ({:.2f} -> {:.2f} mm) with no trial running: stop sent again", confirm_ref_mm_,
                   p.travel_mm);
      if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
    }
    confirm_ref_mm_ = p.travel_mm;
    confirm_ref_ns_ = p.mono_ns;
  } else if (p.mono_ns - confirm_ref_ns_ >= kRestNs) {
    confirm_stop_ = false;
    if (confirm_resends_ > 0) spdlog::info("stand: at rest after {} repeated stop(s)", confirm_resends_);
  }
}

void Daemon::on_indicator_fault(const common::Error& e) {
  spdlog::error("indicator fault: {}", e.message);
  indicator_connected_ = false;
  indicator_error_ = e.message;
  indicator_->close();
  feed_runner([&e](daq::TrialRunner& r) { r.on_fault("indicator: " + e.message, monotonic_ns_now()); });
  feed_motion([&e](daq::StandMotion& m) { m.fault("indicator: " + e.message, monotonic_ns_now()); });
}

void Daemon::on_stand_fault(const common::Error& e) {
  stand_error_ = e.message;
  if (e.code == daq::errc::reply_timeout) {
    // One unanswered query is not yet a fault: the runner aborts when the stand has been
    // silent for [safety] stand_timeout_ms (a loaded host can delay a reply past the
    // driver's 200 ms). The port stays open so a stop can still be written to it.
    if (auto line = stand_timeout_log_.admit(e.message, monotonic_ns_now())) spdlog::warn("stand: {}", *line);
    return;
  }
  spdlog::error("stand fault: {}", e.message);
  // The stop goes out (if the port is still there) before the port is closed.
  feed_runner([&e](daq::TrialRunner& r) { r.on_fault("stand: " + e.message, monotonic_ns_now()); });
  feed_motion([&e](daq::StandMotion& m) { m.fault("stand: " + e.message, monotonic_ns_now()); });
  // A vanished port is closed and reopened by the reconnect loop.
  stand_connected_ = false;
  stand_->close();
}

}  // namespace rig::rigd
