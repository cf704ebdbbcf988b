// The start of a trial (trial_session.hpp): the checks, the method and specimen, the
// runner's configuration, the instrument settings stored with the trial, the stand's own
// limits; and the last contact point read at start-up.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "json_line.hpp"
#include "motion_session.hpp"
#include "rig/common/text.hpp"
#include "rig/common/time.hpp"
#include "stand_limits.hpp"
#include "trial_session.hpp"

namespace rig::rigd {

using common::monotonic_ns_now;
using json = nlohmann::json;

// Why a trial cannot start now, if it cannot: both instruments answering, the database
// writable, no trial running, the stand not moving (`rig stand`, a retreat).
std::optional<std::string> TrialSession::not_ready_to_start() const {
  if (stopping_) return "the daemon is stopping";
  if (trial_) return "trial " + std::to_string(trial_->id) + " is running";
  if (!instruments_.indicator().is_open())
    return "the indicator is not connected (" + instruments_.indicator_error() + ")";
  if (!instruments_.stand_answering(monotonic_ns_now())) {
    const auto& error = instruments_.stand_error();
    return "the stand is not answering" + (error.empty() ? std::string() : " (" + error + ")");
  }
  if (storage_.failing()) return "the database is not accepting writes: " + storage_.error();
  if (storage_.stalled()) return "the database is not accepting writes: no commit for over " +
                                 std::to_string(cfg_.commit_stall_ms) + " ms";
  if (auto what = motion_.moving_what()) return "the stand is moving (" + *what + "): wait for it or `rig stand stop`";
  return std::nullopt;
}

// The method to run (built-in, else stored in the database), after checking that the
// specimen exists; nullopt with `why` otherwise.
// "NAME" runs the built-in of that name, else the latest stored version; "NAME@V" that
// version (rig method add numbers them).
std::optional<common::TestMethod> TrialSession::method_for_start(const control::StartRequest& r, std::string& why) {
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
  auto& store = storage_.store();
  try {
    if (!method) {
      auto rec = store.find_method(ref.name, ref.version);
      if (!rec) {
        why = "no method named '" + r.method + "' (see `rig method list`)";
        return std::nullopt;
      }
      method = rec->method;
    }
    const auto spec = store.specimen(r.specimen_id);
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

// The runner's own start checks, on the instruments as they are now.
std::optional<std::string> TrialSession::start_problem(const common::TestMethod& method, double rate) const {
  if (auto problem = daq::frame_rate_problem(rate, method)) return problem;
  if (auto problem = daq::stand_poll_problem(cfg_.stand.poll_interval_ms, method)) return problem;
  // A cone below the last contact point may sit in the soil (an abort whose retreat could
  // not run, the stand's keypad): the zero and the approach would start from in there.
  if (auto problem = daq::below_contact_problem(
          instruments_.travel_mm(), last_contact_ ? std::optional<double>(last_contact_->travel_mm) : std::nullopt))
    return problem;
  // The reading now, before the zero: a cone still in the soil is refused here already.
  if (method.zero_indicator)
    if (auto problem = daq::zero_preload_problem(instruments_.force_n(), cfg_.safety.zero_preload_limit_n))
      return problem;
  return std::nullopt;
}

daq::RunnerConfig TrialSession::runner_config(const common::TestMethod& method, double rate) const {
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
// limits; then the margin of stand_limits_around further out.
daq::StandLimits TrialSession::stand_limits_for(const common::TestMethod& m) const {
  const double down_mm = m.max_approach_mm + m.penetration_depth_mm;
  const double up_mm = std::max(m.return_height_mm, m.extraction_overtravel_mm);
  const double travel_mm = instruments_.travel_mm();
  return stand_limits_around(std::max(cfg_.safety.soft_lower_mm, travel_mm - down_mm),
                             std::min(cfg_.safety.soft_upper_mm, travel_mm + up_mm));
}

// Stored with the trial: what the instruments were set to and how fast the indicator sent.
std::string TrialSession::instrument_settings_json(const daq::RunnerConfig& rc, double rate) const {
  const json settings{
      {"indicator", {{"port", cfg_.indicator.port}, {"baud", cfg_.indicator.baud},
                     {"framing", cfg_.indicator.framing}, {"format", std::string(daq::to_string(cfg_.indicator.format))},
                     {"mode", std::string(daq::to_string(cfg_.indicator.mode))}, {"device_id", cfg_.indicator.device_id},
                     {"measured_frame_rate_hz", rate}, {"zero", rc.software_zero ? "software" : "ddMZ"},
                     {"read_hold_ms", instruments_.indicator().settings().effective_read_hold().count()}}},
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

std::string TrialSession::start(const control::StartRequest& r, const db::Caller& caller) {
  // Checked here for both transports (the control socket's parser checks it too, the web's
  // does not): the operator's name is stored and printed on terminals.
  if (auto p = common::text_problem(r.operator_name, common::kMaxNameChars)) return refusal("operator: " + *p);
  if (auto why = not_ready_to_start()) return refusal(*why);
  std::string why;
  const auto method = method_for_start(r, why);
  if (!method) return refusal(why);
  const double rate = instruments_.frame_rate_hz();
  if (rate <= 0.0) return refusal("the indicator's frame rate is still being measured: retry in a second");
  if (auto problem = start_problem(*method, rate)) return refusal(*problem);

  const daq::RunnerConfig rc = runner_config(*method, rate);
  db::Id id = 0;
  try {
    db::TrialStart ts;
    ts.specimen_id = r.specimen_id;
    ts.method_id = storage_.store().ensure_method(*method);
    ts.operator_name = r.operator_name;
    ts.caller = caller;
    ts.instrument_settings_json = instrument_settings_json(rc, rate);
    id = storage_.store().begin_trial(ts);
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
  instruments_.stand().set_limits(limits.lower_mm, limits.upper_mm);
  spdlog::info("trial {}: stand limits set to [{:.2f}, {:.2f}] mm", id, limits.lower_mm, limits.upper_mm);
  trial_->runner.start(now);
  execute_actions();
  ticker_.start();
  return json_line({{"ok", true}, {"trial_id", id}, {"frame_rate_hz", rate}});
}

// At start-up: the newest trial with a contact point, for the below-contact refusal and
// `rig stand return` after a restart.
void TrialSession::load_last_contact() {
  try {
    auto& store = storage_.store();
    std::optional<db::TrialRecord> newest;
    for (auto& t : store.list_trials())
      if (t.contact_travel_mm && (!newest || t.id > newest->id)) newest = t;
    if (!newest) return;
    LastContact c{newest->id, *newest->contact_travel_mm, common::TestMethod{}.return_height_mm};
    if (auto m = common::find_builtin_method(newest->method_name)) c.return_height_mm = m->return_height_mm;
    else if (auto rec = store.find_method(newest->method_name)) c.return_height_mm = rec->method.return_height_mm;
    last_contact_ = c;
    spdlog::info("last contact point: trial {} at {:.2f} mm", c.trial_id, c.travel_mm);
  } catch (const std::exception& e) {
    spdlog::error("last contact point not read: {}", e.what());
  }
}

}  // namespace rig::rigd
