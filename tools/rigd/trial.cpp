// A trial's lifecycle in rigd: starting it (checks, the runner's configuration, the
// instrument settings stored with it), feeding the runner, carrying out its actions on the
// instruments, and closing the trial when the runner is done.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "daemon.hpp"
#include "json_line.hpp"
#include "rig/common/text.hpp"
#include "rig/common/time.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using common::unix_ns_now;
using json = nlohmann::json;

// Every event the runner sees (except a force sample, see on_force) goes through here: the
// runner decides, its actions go out to the instruments, and the trial is closed if that
// event ended it. Nothing happens when no trial runs.
void Daemon::feed_runner(const std::function<void(daq::TrialRunner&)>& event) {
  if (!trial_) return;
  event(trial_->runner);
  execute_actions();
  finish_trial_if_done();
}

void Daemon::execute_actions() {
  if (!trial_) return;
  for (const auto& a : trial_->runner.take_actions()) {
    switch (a.kind) {
      case daq::ActionKind::stop:
        if (auto st = stand_->stop_now(); !st) spdlog::error("stand: stop failed: {}", st.error().message);
        break;
      case daq::ActionKind::set_speed:
        stand_->set_speed(a.speed_mm_min);
        stand_->set_poll_interval(
            daq::travel_poll_interval(std::chrono::milliseconds(cfg_.stand.poll_interval_ms), a.speed_mm_min));
        break;
      case daq::ActionKind::move_down:
        stand_->move_down();
        break;
      case daq::ActionKind::move_up:
        stand_->move_up();
        break;
      case daq::ActionKind::zero_indicator:
        indicator_->zero([this](common::Status st) {
          feed_runner([&st](daq::TrialRunner& r) {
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
void Daemon::publish_phase_events() {
  for (const auto& ev : trial_->runner.take_phase_events()) {
    writer_->enqueue(trial_->id, ev);
    if (ev.phase == common::Phase::penetration && trial_->runner.contact_found()) {
      writer_->enqueue_contact(trial_->id, trial_->runner.contact_travel_mm(), trial_->runner.contact_mono_ns());
      tighten_stand_limits_at_contact();
    }
    spdlog::info("trial {}: {}", trial_->id, common::to_string(ev.phase));
    publish(json_line({{"event", "phase"}, {"trial_id", trial_->id}, {"phase", common::to_string(ev.phase)}}));
  }
}

// The live line's event (rig run, rig watch; at most 20 a second, see on_force): the phase,
// depth and force, the peaks so far, and in the approach how far the cone has come, how
// much of the fast part is left and how far the surface is expected (at the last contact).
std::string Daemon::live_sample_event(const ActiveTrial& t, const common::ForceSample& zeroed) const {
  const auto& r = t.runner;
  json ev{{"event", "sample"}, {"trial_id", t.id}, {"phase", common::to_string(r.phase())},
          {"depth_mm", r.depth_mm()}, {"force_n", zeroed.force_n}, {"travel_mm", last_travel_mm_},
          {"t_s", (zeroed.mono_ns - t.started_mono_ns) * 1e-9},
          {"compressive_peak_n", nullable(t.peaks.compressive_n)}, {"adhesive_peak_n", nullable(t.peaks.adhesive_n)}};
  if (r.phase() == common::Phase::approach) {
    const auto& m = r.config().method;
    ev["approach_mm"] = r.approach_travel_mm();
    ev["max_approach_mm"] = m.max_approach_mm;
    if (r.in_fast_approach()) ev["fast_left_mm"] = std::max(0.0, m.fast_approach_mm - r.approach_travel_mm());
    if (t.expected_surface_mm) ev["surface_in_mm"] = last_travel_mm_ - *t.expected_surface_mm;
  }
  return json_line(ev);
}

void Daemon::finish_trial_if_done() {
  if (!trial_ || !trial_->runner.finished()) return;
  flush_web_points();  // the last points before "finished"
  auto& r = trial_->runner;
  const db::Id id = trial_->id;
  const bool ok = r.outcome() == daq::Outcome::completed;
  writer_->finish_trial(id, ok ? db::TrialStatus::completed : db::TrialStatus::aborted, r.abort_reason(), unix_ns_now(),
                        {}, trial_->aborted_by);
  LastTrial lt{id, ok ? "completed" : "aborted", r.abort_reason()};
  // The end of a trial is committed durably; results are computed from the stored raw samples.
  // Not while the writer is failing or stalled: the flush would only hold the event loop (and
  // the watchdog, the control socket, the other instrument) for its whole timeout.
  if (!writer_->failing() && !storage_stalled() && writer_->flush_durable(std::chrono::seconds(3))) {
    try {
      auto res = store_->compute_results(id);
      if (res.has_penetration) lt.compressive_n = res.compressive_n;
      if (res.has_extraction) lt.adhesive_n = res.adhesive_n;
    } catch (const std::exception& e) {
      spdlog::error("trial {}: results not computed: {}", id, e.what());
    }
  } else {
    spdlog::error("trial {}: end of trial not committed yet (storage failing): samples are kept in memory", id);
  }
  if (ok) spdlog::info("trial {} completed: compressive {:.3f} N, adhesive {:.3f} N", id, lt.compressive_n.value_or(0.0),
                       lt.adhesive_n.value_or(0.0));
  else spdlog::warn("trial {} aborted: {} ({} force samples kept)", id, lt.reason, trial_->n_force);
  publish(json_line({{"event", "finished"}, {"trial_id", id}, {"status", lt.status}, {"reason", lt.reason},
                                {"compressive_n", nullable(lt.compressive_n)}, {"adhesive_n", nullable(lt.adhesive_n)},
                                {"force_samples", trial_->n_force}, {"position_samples", trial_->n_position}}));
  last_trial_ = lt;
  if (r.contact_found()) last_contact_ = LastContact{id, r.contact_travel_mm(), r.config().method.return_height_mm};
  const daq::TrialRunner runner = r;
  trial_.reset();
  // The stop confirmation and the idle watch read the travel at the configured rate.
  if (stand_) stand_->set_poll_interval(std::chrono::milliseconds(cfg_.stand.poll_interval_ms));
  arm_stop_confirmation();
  if (!ok) retreat_after_abort(runner, id);
}

// Why a trial cannot start now, if it cannot: both instruments answering, the database
// writable, no trial running, the stand not moving (`rig stand`, a retreat).
std::optional<std::string> Daemon::not_ready_to_start() const {
  if (stopping_) return "the daemon is stopping";
  if (trial_) return "trial " + std::to_string(trial_->id) + " is running";
  if (!indicator_->is_open()) return "the indicator is not connected (" + indicator_error_ + ")";
  if (!stand_->is_open() || !have_travel_ || monotonic_ns_now() - last_position_mono_ns_ > 1'000'000'000)
    return "the stand is not answering" + (stand_error_.empty() ? std::string() : " (" + stand_error_ + ")");
  if (writer_->failing()) return "the database is not accepting writes: " + storage_error_;
  if (storage_stalled()) return "the database is not accepting writes: no commit for over " +
                                std::to_string(cfg_.commit_stall_ms) + " ms";
  if (motion_) return "the stand is moving (" + motion_->what + "): wait for it or `rig stand stop`";
  return std::nullopt;
}

// The method to run (built-in, else stored in the database), after checking that the
// specimen exists; nullopt with `why` otherwise.
// "NAME" runs the built-in of that name, else the latest stored version; "NAME@V" that
// version (rig method add numbers them).
std::optional<common::TestMethod> Daemon::method_for_start(const StartRequest& r, std::string& why) {
  common::MethodRef ref;
  try {
    ref = common::parse_method_ref(r.method);
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return std::nullopt;
  }
  auto method = common::find_builtin_method(ref.name);
  if (method && ref.version && *ref.version != method->version) {
    why = "built-in method '" + ref.name + "' has only version " + std::to_string(method->version);
    return std::nullopt;
  }
  try {
    if (!method) {
      auto rec = store_->find_method(ref.name, ref.version);
      if (!rec) {
        why = "no method named '" + r.method + "' (see `rig method list`)";
        return std::nullopt;
      }
      method = rec->method;
    }
    const auto spec = store_->specimen(r.specimen_id);
    if (!spec) {
      why = "no specimen " + std::to_string(r.specimen_id);
      return std::nullopt;
    }
    // A corrected specimen (rig specimen edit after trials used it) lives on as a new row:
    // trials go on that one, so the old values never gain a trial they were wrong for.
    if (spec->superseded_by_id) {
      why = "specimen " + std::to_string(r.specimen_id) + " was corrected: its current version is specimen " +
            std::to_string(*spec->superseded_by_id) + " (rig specimen show " +
            std::to_string(*spec->superseded_by_id) + ")";
      return std::nullopt;
    }
  } catch (const std::exception& e) {
    why = std::string("database: ") + e.what();
    return std::nullopt;
  }
  return method;
}

daq::RunnerConfig Daemon::runner_config(const common::TestMethod& method, double rate) const {
  daq::RunnerConfig rc;
  rc.method = method;
  // The load cell's limit ([safety] force_limit_n) applies over the method's.
  rc.method.force_limit_n = std::min(method.force_limit_n, cfg_.safety.force_limit_n);
  rc.soft_lower_mm = cfg_.safety.soft_lower_mm;
  rc.soft_upper_mm = cfg_.safety.soft_upper_mm;
  // Several frame periods of silence, never less than the configured timeout.
  rc.indicator_timeout_ns = std::max<std::int64_t>(cfg_.safety.indicator_timeout_ms * 1'000'000LL,
                                                   static_cast<std::int64_t>(5e9 / rate));
  rc.stand_timeout_ns = cfg_.safety.stand_timeout_ms * 1'000'000LL;
  rc.software_zero = cfg_.indicator.mode != daq::IndicatorMode::command;
  rc.zero_preload_limit_n = cfg_.safety.zero_preload_limit_n;
  return rc;
}

// The stand's own travel limits for this trial (ESM303 PC-control `g`/`h`): the stand
// stops itself there even if rigd is gone or the stand no longer listens. The travel the
// trial may use: below the start the whole approach and the depth under its deepest
// contact, above it the park height (or the extraction's overtravel), cut to the soft
// limits; then kStandLimitMarginMm further out, a backstop just beyond every bound rigd
// checks itself (a stop's overtravel and one poll of detection lag are < 1 mm each), so
// rigd's own abort (at the soft limit, say) comes first and names the cause.
daq::StandLimits Daemon::stand_limits_for(const common::TestMethod& m) const {
  const double down_mm = m.max_approach_mm + m.penetration_depth_mm;
  const double up_mm = std::max(m.return_height_mm, m.extraction_overtravel_mm);
  return stand_limits_around(std::max(cfg_.safety.soft_lower_mm, last_travel_mm_ - down_mm),
                             std::min(cfg_.safety.soft_upper_mm, last_travel_mm_ + up_mm));
}

// Once the soil is found, the deepest the trial may go is known: the contact point less the
// depth. The stand's lower limit moves up to there (less the margin), so a stand that no
// longer obeys rigd (or a rigd that is gone) stops kStandLimitMarginMm below the method's
// depth instead of after the whole unused approach: 72 mm into the soil for a 15 mm method
// with the default 60 mm approach. The upper limit stays.
void Daemon::tighten_stand_limits_at_contact() {
  const auto& m = trial_->runner.config().method;
  const double deepest_mm =
      std::max(cfg_.safety.soft_lower_mm, trial_->runner.contact_travel_mm() - m.penetration_depth_mm);
  const daq::StandLimits tight = stand_limits_around(deepest_mm, trial_->stand_limits.upper_mm);
  trial_->stand_limits.lower_mm = tight.lower_mm;  // the upper one was programmed with its margin already
  stand_->set_limits(trial_->stand_limits.lower_mm, trial_->stand_limits.upper_mm);
  spdlog::info("trial {}: contact at {:.2f} mm: stand lower limit tightened to {:.2f} mm", trial_->id,
               trial_->runner.contact_travel_mm(), trial_->stand_limits.lower_mm);
}

// The stand's limits for a motion using [lower_mm, upper_mm]: kStandLimitMarginMm further
// out, in the limit commands' NNN.NN field.
daq::StandLimits Daemon::stand_limits_around(double lower_mm, double upper_mm) {
  constexpr double kStandLimitMarginMm = 2.0;
  constexpr double kField = 999.99;  // the command's NNN.NN field
  return {std::clamp(lower_mm - kStandLimitMarginMm, -kField, kField),
          std::clamp(upper_mm + kStandLimitMarginMm, -kField, kField)};
}

// Stored with the trial: what the instruments were set to and how fast the indicator sent.
std::string Daemon::instrument_settings_json(const daq::RunnerConfig& rc, double rate) const {
  const json settings{
      {"indicator", {{"port", cfg_.indicator.port}, {"baud", cfg_.indicator.baud},
                     {"framing", cfg_.indicator.framing}, {"format", std::string(daq::to_string(cfg_.indicator.format))},
                     {"mode", std::string(daq::to_string(cfg_.indicator.mode))}, {"device_id", cfg_.indicator.device_id},
                     {"measured_frame_rate_hz", rate}, {"zero", rc.software_zero ? "software" : "ddMZ"},
                     {"read_hold_ms", indicator_->settings().effective_read_hold().count()}}},
      {"stand", {{"port", cfg_.stand.port}, {"protocol", cfg_.stand.protocol}, {"baud", cfg_.stand.baud},
                 {"poll_interval_ms", cfg_.stand.poll_interval_ms},
                 // slow phases: once per 0.01 mm digit, at most this far apart (travel_poll_interval)
                 {"slow_phase_poll_max_ms", daq::kSlowPollMaxMs}}},
      {"safety", {{"soft_lower_mm", rc.soft_lower_mm}, {"soft_upper_mm", rc.soft_upper_mm},
                  {"indicator_timeout_ms", rc.indicator_timeout_ns / 1'000'000},
                  {"stand_timeout_ms", cfg_.safety.stand_timeout_ms},
                  {"force_limit_n", rc.method.force_limit_n}}}};
  return json_line(settings);
}

std::string Daemon::start_trial(const StartRequest& r, const db::Caller& caller) {
  // Checked here for both transports (the control socket's parser checks it too, the web's
  // does not): the operator's name is stored and printed on terminals.
  if (auto p = common::text_problem(r.operator_name, common::kMaxNameChars)) return refusal("operator: " + *p);
  if (auto why = not_ready_to_start()) return refusal(*why);
  std::string why;
  const auto method = method_for_start(r, why);
  if (!method) return refusal(why);
  const double rate = frame_rate_hz();
  if (rate <= 0.0) return refusal("the indicator's frame rate is still being measured: retry in a second");
  if (auto problem = daq::frame_rate_problem(rate, *method)) return refusal(*problem);
  if (auto problem = daq::stand_poll_problem(cfg_.stand.poll_interval_ms, *method)) return refusal(*problem);
  // A cone below the last contact point may sit in the soil (an abort whose retreat could
  // not run, the stand's keypad): the zero and the approach would start from in there.
  if (auto problem = daq::below_contact_problem(
          last_travel_mm_, last_contact_ ? std::optional<double>(last_contact_->travel_mm) : std::nullopt))
    return refusal(*problem);
  // The reading now, before the zero: a cone still in the soil is refused here already.
  if (method->zero_indicator)
    if (auto problem = daq::zero_preload_problem(last_force_n_, cfg_.safety.zero_preload_limit_n))
      return refusal(*problem);

  const daq::RunnerConfig rc = runner_config(*method, rate);
  db::Id id = 0;
  try {
    db::TrialStart ts;
    ts.specimen_id = r.specimen_id;
    ts.method_id = store_->ensure_method(*method);
    ts.operator_name = r.operator_name;
    ts.caller = caller;
    ts.instrument_settings_json = instrument_settings_json(rc, rate);
    id = store_->begin_trial(ts);
  } catch (const std::exception& e) {
    return refusal(std::string("database: ") + e.what());
  }
  const auto now = monotonic_ns_now();
  trial_.emplace(id, method->name, daq::TrialRunner(rc), now);
  if (last_contact_) trial_->expected_surface_mm = last_contact_->travel_mm;
  spdlog::info("trial {} started: specimen {}, method {} v{}, indicator {:.1f} frames/s", id, r.specimen_id,
               method->name, method->version, rate);
  // The stand's own limits go out before any motion (the commands are sent in order).
  const daq::StandLimits limits = stand_limits_for(*method);
  trial_->stand_limits = limits;
  stand_->set_limits(limits.lower_mm, limits.upper_mm);
  spdlog::info("trial {}: stand limits set to [{:.2f}, {:.2f}] mm", id, limits.lower_mm, limits.upper_mm);
  trial_->runner.start(now);
  execute_actions();
  schedule_tick();
  return json_line({{"ok", true}, {"trial_id", id}, {"frame_rate_hz", rate}});
}

}  // namespace rig::rigd
