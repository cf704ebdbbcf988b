// A trial's lifecycle in rigd (trial_session.hpp): feeding the runner, carrying out its
// actions on the instruments, writing the samples, the events, the end of the trial and the
// retreat after an abort. The start is in trial_start.cpp.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "json_line.hpp"
#include "motion_session.hpp"
#include "rig/common/time.hpp"
#include "stand_limits.hpp"
#include "trial_end_event.hpp"
#include "trial_session.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using common::unix_ns_now;
using json = nlohmann::json;

TrialSession::TrialSession(const control::Config& cfg, Instruments& instruments, Storage& storage, MotionSession& motion,
                           Events& events, Ticker& ticker)
    : cfg_(cfg), instruments_(instruments), storage_(storage), motion_(motion), events_(events), ticker_(ticker) {}

std::optional<db::Id> TrialSession::running_id() const {
  if (!trial_) return std::nullopt;
  return trial_->id;
}

// Every event the runner sees (except a force sample, see on_force) goes through here: the
// runner decides, its actions go out to the instruments, and the trial is closed if that
// event ended it. Nothing happens when no trial runs.
void TrialSession::feed(const std::function<void(daq::TrialRunner&)>& event) {
  if (!trial_) return;
  event(trial_->runner);
  execute_actions();
  finish_if_done();
}

bool TrialSession::on_force(const common::ForceSample& raw) {
  if (!trial_) return false;
  // Not feed(): the live line goes out between the actions and the end of the trial, so a
  // subscriber sees the sample that ended a trial before "finished".
  auto& t = *trial_;
  t.runner.on_force(raw);
  common::ForceSample s = raw;
  s.force_n = raw.force_n - t.runner.zero_offset_n();  // stored after the (software) zero
  instruments_.show_force(s.force_n);
  t.peaks.add(t.runner.phase(), s.force_n);
  storage_.writer().enqueue(t.id, s, raw.mono_ns);
  ++t.n_force;
  events_.trial_point({t.id, t.runner.phase(), t.n_force, s.mono_ns, (s.mono_ns - t.started_mono_ns) * 1e-9,
                       t.runner.depth_mm(), s.force_n, instruments_.travel_mm()});
  execute_actions();
  // Live stream, at most 20 lines/s, for `rig run`.
  if (s.mono_ns - t.last_live_ns >= 50'000'000 && events_.live_wanted()) {
    t.last_live_ns = s.mono_ns;
    events_.publish(live_sample_event(t, s));
  }
  finish_if_done();
  return true;
}

bool TrialSession::on_position(const common::PositionSample& p) {
  if (!trial_) return false;
  feed([this, &p](daq::TrialRunner& r) {
    r.on_position(p);
    storage_.writer().enqueue(trial_->id, p, p.mono_ns);
    ++trial_->n_position;
  });
  return true;
}

void TrialSession::on_fault(const std::string& what) {
  feed([&what](daq::TrialRunner& r) { r.on_fault(what, monotonic_ns_now()); });
}

void TrialSession::on_tick(std::int64_t now_ns) {
  feed([now_ns](daq::TrialRunner& r) { r.on_tick(now_ns); });
  if (trial_) check_commit_stall();
}

std::string TrialSession::abort(const control::AbortRequest& a, const db::Caller& caller) {
  const db::Id id = trial_->id;
  trial_->aborted_by = caller;
  feed([&a](daq::TrialRunner& r) { r.abort(a.reason, monotonic_ns_now()); });
  return json_line({{"ok", true}, {"trial_id", id}, {"aborted", true}});
}

void TrialSession::abort_by_rigd(const std::string& reason) {
  feed([&reason](daq::TrialRunner& r) { r.abort(reason, monotonic_ns_now()); });
}

bool TrialSession::shut_down(const std::string& reason) {
  stopping_ = true;
  if (!trial_) return false;
  abort_by_rigd(reason);
  return true;
}

void TrialSession::execute_actions() {
  if (!trial_) return;
  auto& stand = instruments_.stand();
  for (const auto& a : trial_->runner.take_actions()) {
    switch (a.kind) {
      case daq::ActionKind::stop:
        instruments_.stop_stand();
        break;
      case daq::ActionKind::set_speed:
        stand.set_speed(a.speed_mm_min);
        stand.set_poll_interval(
            daq::travel_poll_interval(std::chrono::milliseconds(cfg_.stand.poll_interval_ms), a.speed_mm_min));
        break;
      case daq::ActionKind::move_down:
        stand.move_down();
        break;
      case daq::ActionKind::move_up:
        stand.move_up();
        break;
      case daq::ActionKind::zero_indicator:
        instruments_.indicator().zero([this](common::Status st) {
          feed([&st](daq::TrialRunner& r) {
            r.on_zero_result(st.ok(), st.ok() ? "" : st.error().message, monotonic_ns_now());
          });
        });
        break;
    }
  }
  publish_phase_events();
}

// Phase changes go to the database (with the contact point when penetration starts), the
// log and the subscribers.
void TrialSession::publish_phase_events() {
  for (const auto& ev : trial_->runner.take_phase_events()) {
    storage_.writer().enqueue(trial_->id, ev);
    if (ev.phase == common::Phase::penetration && trial_->runner.contact_found()) {
      storage_.writer().enqueue_contact(trial_->id, trial_->runner.contact_travel_mm(),
                                        trial_->runner.contact_mono_ns());
      tighten_stand_limits_at_contact();
    }
    spdlog::info("trial {}: {}", trial_->id, common::to_string(ev.phase));
    events_.publish(json_line({{"event", "phase"}, {"trial_id", trial_->id}, {"phase", common::to_string(ev.phase)}}));
  }
}

// The live line's event (rig run, rig watch; at most 20 a second, see on_force): the phase,
// depth and force, the peaks so far, and in the approach how far the cone has come, how
// much of the fast part is left and how far the surface is expected (at the last contact).
std::string TrialSession::live_sample_event(const ActiveTrial& t, const common::ForceSample& zeroed) const {
  const auto& r = t.runner;
  const double travel_mm = instruments_.travel_mm();
  json ev{{"event", "sample"}, {"trial_id", t.id}, {"phase", common::to_string(r.phase())},
          {"depth_mm", r.depth_mm()}, {"force_n", zeroed.force_n}, {"travel_mm", travel_mm},
          {"t_s", (zeroed.mono_ns - t.started_mono_ns) * 1e-9},
          {"compressive_peak_n", nullable(t.peaks.compressive_n)}, {"adhesive_peak_n", nullable(t.peaks.adhesive_n)}};
  if (r.phase() == common::Phase::approach) {
    const auto& m = r.config().method;
    ev["approach_mm"] = r.approach_travel_mm();
    ev["max_approach_mm"] = m.max_approach_mm;
    if (r.in_fast_approach()) ev["fast_left_mm"] = std::max(0.0, m.fast_approach_mm - r.approach_travel_mm());
    if (t.expected_surface_mm) ev["surface_in_mm"] = travel_mm - *t.expected_surface_mm;
  }
  return json_line(ev);
}

void TrialSession::finish_if_done() {
  if (!trial_ || !trial_->runner.finished()) return;
  auto& r = trial_->runner;
  events_.trial_ending(trial_->id, r.phase(), trial_->n_force);  // the browser's last points before "finished"
  const db::Id id = trial_->id;
  const bool ok = r.outcome() == daq::Outcome::completed;
  const LastTrial lt = commit_end(*trial_);
  if (ok) spdlog::info("trial {} completed: compressive {:.3f} N, adhesive {:.3f} N", id, lt.compressive_n.value_or(0.0),
                       lt.adhesive_n.value_or(0.0));
  else spdlog::warn("trial {} aborted: {} ({} force samples kept)", id, lt.reason, trial_->n_force);
  events_.publish(finished_event(storage_.store(), TrialEnd{id, lt.status, lt.reason, lt.compressive_n, lt.adhesive_n,
                                                           static_cast<std::int64_t>(trial_->n_force),
                                                           static_cast<std::int64_t>(trial_->n_position), lt.committed}));
  last_trial_ = lt;
  if (r.contact_found()) last_contact_ = LastContact{id, r.contact_travel_mm(), r.config().method.return_height_mm};
  const daq::TrialRunner runner = r;
  trial_.reset();
  // The stop confirmation and the idle watch read the travel at the configured rate.
  instruments_.stand().set_poll_interval(std::chrono::milliseconds(cfg_.stand.poll_interval_ms));
  motion_.watch_to_rest();
  if (!ok) retreat_after_abort(runner, id);
}

// The trial's end goes to the writer, and is committed durably; results are computed from
// the stored raw samples. Not while the writer is failing or stalled: the flush would only
// hold the event loop (and the watchdog, the control socket, the other instrument) for its
// whole timeout.
TrialSession::LastTrial TrialSession::commit_end(const ActiveTrial& t) {
  const auto& r = t.runner;
  const bool ok = r.outcome() == daq::Outcome::completed;
  auto& writer = storage_.writer();
  writer.finish_trial(t.id, ok ? db::TrialStatus::completed : db::TrialStatus::aborted, r.abort_reason(), unix_ns_now(),
                      {}, t.aborted_by);
  LastTrial lt{t.id, ok ? "completed" : "aborted", r.abort_reason(), std::nullopt, std::nullopt};
  if (!writer.failing() && !storage_.stalled() && writer.flush_durable(std::chrono::seconds(3))) {
    lt.committed = true;
    try {
      auto res = storage_.store().compute_results(t.id);
      if (res.has_penetration) lt.compressive_n = res.compressive_n;
      if (res.has_extraction) lt.adhesive_n = res.adhesive_n;
    } catch (const std::exception& e) {
      spdlog::error("trial {}: results not computed: {}", t.id, e.what());
    }
  } else {
    spdlog::error("trial {}: end of trial not committed yet (storage failing): samples are kept in memory", t.id);
  }
  return lt;
}

// After an abort the cone goes back above the contact point (contact + the method's
// return_height_mm) at the method's approach speed, as a motion with every watch, unless
// the abort was an instrument fault (TrialRunner::retreat_wanted) or the daemon stops.
// Not stored with the trial (its end is already written): logged, and broadcast as a
// "stand" event with the trial's id.
void TrialSession::retreat_after_abort(const daq::TrialRunner& r, db::Id trial_id) {
  if (!r.retreat_wanted()) {
    spdlog::info("trial {}: no retreat ({})", trial_id,
                 r.contact_found() ? "an instrument fault: motion only stopped" : "no contact: the cone is clear");
    return;
  }
  if (stopping_ || !instruments_.stand().is_open()) return;
  const auto& method = r.config().method;
  const double travel_mm = instruments_.travel_mm();
  daq::MotionOrder o;
  o.up = true;
  o.speed_mm_min = method.approach_speed_mm_min;
  o.target_mm = std::min(r.contact_travel_mm() + method.return_height_mm, cfg_.safety.soft_upper_mm);
  if (travel_mm >= *o.target_mm - kAtTargetMm) return;
  const daq::MotionWatch w = motion_.watch(method.force_limit_n);
  if (auto problem = daq::motion_problem(w, o, travel_mm)) {
    spdlog::error("trial {}: no retreat: {}", trial_id, *problem);
    return;
  }
  char what[120];
  std::snprintf(what, sizeof what, "retreat after trial %lld to %.2f mm", static_cast<long long>(trial_id), *o.target_mm);
  spdlog::warn("trial {}: retreating above the contact point ({:.2f} mm) to {:.2f} mm at {:.1f} mm/min from {:.2f} mm",
               trial_id, r.contact_travel_mm(), *o.target_mm, o.speed_mm_min, travel_mm);
  motion_.begin(o, w, what, r.zero_offset_n(), trial_id);
}

// Called by the tick while a trial runs: records waiting longer than commit_stall_ms
// abort it, naming the storage as the cause.
void TrialSession::check_commit_stall() {
  if (!trial_ || trial_->runner.finished()) return;
  const std::int64_t waited_ns = storage_.writer().uncommitted_for_ns(monotonic_ns_now());
  if (waited_ns < cfg_.commit_stall_ms * 1'000'000LL) return;
  const std::string why = fmt::format("storage: no commit for {:.1f} s while samples are pending (the database "
                                      "is busy or its disk does not answer)", waited_ns * 1e-9);
  spdlog::error("trial {}: {}", trial_->id, why);
  feed([&why](daq::TrialRunner& r) { r.abort(why, monotonic_ns_now()); });
}

// Once the soil is found, the deepest the trial may go is known: the contact point less the
// depth. The stand's lower limit moves up to there (less the margin), so a stand that no
// longer obeys rigd (or a rigd that is gone) stops kStandLimitMarginMm below the method's
// depth instead of after the whole unused approach: 72 mm into the soil for a 15 mm method
// with the default 60 mm approach. The upper limit stays.
void TrialSession::tighten_stand_limits_at_contact() {
  const auto& m = trial_->runner.config().method;
  const double deepest_mm =
      std::max(cfg_.safety.soft_lower_mm, trial_->runner.contact_travel_mm() - m.penetration_depth_mm);
  const daq::StandLimits tight = stand_limits_around(deepest_mm, trial_->stand_limits.upper_mm);
  trial_->stand_limits.lower_mm = tight.lower_mm;  // the upper one was programmed with its margin already
  instruments_.stand().set_limits(trial_->stand_limits.lower_mm, trial_->stand_limits.upper_mm);
  spdlog::info("trial {}: contact at {:.2f} mm: stand lower limit tightened to {:.2f} mm", trial_->id,
               trial_->runner.contact_travel_mm(), trial_->stand_limits.lower_mm);
}

// `status`: the state, the running trial and the last one.
void TrialSession::describe(json& j) const {
  j["state"] = trial_ ? "running" : (stopping_ ? "stopping" : "idle");
  if (trial_)
    j["trial"] = {{"id", trial_->id}, {"method", trial_->method_name}, {"phase", common::to_string(trial_->runner.phase())},
                  {"depth_mm", trial_->runner.depth_mm()}, {"force_n", instruments_.force_n()},
                  {"force_samples", trial_->n_force}};
  if (last_trial_)
    j["last_trial"] = {{"id", last_trial_->id}, {"status", last_trial_->status}, {"reason", last_trial_->reason},
                       {"compressive_n", nullable(last_trial_->compressive_n)},
                       {"adhesive_n", nullable(last_trial_->adhesive_n)}};
}

}  // namespace rig::rigd
