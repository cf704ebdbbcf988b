#pragma once
// The trial runner: the test protocol (paper §2.3) as a pure,
// event-driven state machine. It does no I/O: the daemon feeds it force frames, position
// readings, clock ticks and faults, and executes the actions it returns (stand commands,
// indicator zero) right away. Keeping it pure lets every safety rule be unit-tested
// without ports, and the stop-on-fault latency is the daemon's call overhead only.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/common/method.hpp"
#include "rig/common/phase.hpp"
#include "rig/common/samples.hpp"

namespace rig::daq {

struct RunnerConfig {
  common::TestMethod method;
  // Absolute stand travel limits (stand coordinates: up positive). Outside = abort.
  double soft_lower_mm = -80.0;
  double soft_upper_mm = 80.0;
  // No force frame for this long = abort. The daemon sets it from the measured frame
  // period (several periods, at least 250 ms).
  std::int64_t indicator_timeout_ns = 500'000'000;
  // No stand reply for this long = abort.
  std::int64_t stand_timeout_ns = 500'000'000;
  // true: the indicator cannot zero on command (stream mode), so the runner averages
  // `software_zero_samples` frames with the cone clear and subtracts that offset.
  bool software_zero = true;
  int software_zero_samples = 20;
  std::int64_t zero_timeout_ns = 3'000'000'000;
  // A zero is refused when the indicator reads more than this before it (the mean of the
  // software-zero frames): a cone left in the soil after a crash would otherwise be zeroed
  // and its load hidden from force_limit_n. Default: 2 % of the 981 N (100 kgf) load-cell
  // capacity (paper Table 2); rigd sets it from [safety].
  double zero_preload_limit_n = 0.02 * 981.0;
};

// Bounds of the runner's own watch (daq/README.md, "Safety bounds").
// A stop at depth not yet seen to take effect is repeated this often: at the ESM303's
// 500 mm/min a lost stop costs 0.42 mm of overtravel instead of the 2 s abort's 16.7 mm.
inline constexpr std::int64_t kStopRepeatNs = 50'000'000;
// Every moving phase must end within kPhaseTimeFactor x distance / speed + kPhaseMarginNs
// (a lost `d`/`u`, or a stand that stalls, would otherwise leave it waiting for ever).
inline constexpr double kPhaseTimeFactor = 1.5;
inline constexpr std::int64_t kPhaseMarginNs = 2'000'000'000;
// That bound, in s, for `distance_mm` at `speed_mm_min` (a trial's phase, a `rig stand` move).
inline double motion_time_bound_s(double distance_mm, double speed_mm_min) {
  return kPhaseTimeFactor * distance_mm / speed_mm_min * 60.0 + kPhaseMarginNs * 1e-9;
}

// The extraction ends at the contact point once the force has settled at baseline: the
// median of the forces of the last kBaselineWindowNs within the method's baseline_band_n,
// over at least kBaselineMinSamples frames (TrialRunner::at_baseline). 0.5 s is 0.04 mm of
// the paper's 5 mm/min extraction, and 5 frames at the slowest 10 frames/s A/D rate.
inline constexpr std::int64_t kBaselineWindowNs = 500'000'000;
inline constexpr int kBaselineMinSamples = 5;

enum class ActionKind { stop, set_speed, move_down, move_up, zero_indicator };
struct Action {
  ActionKind kind;
  double speed_mm_min = 0.0;
};

enum class Outcome { running, completed, aborted };

class TrialRunner {
 public:
  explicit TrialRunner(RunnerConfig cfg);

  // Starts the protocol: zeroing, then approach. `now` is the host monotonic clock.
  void start(std::int64_t now_ns);

  // Inputs. Forces are the indicator's reading in N (compression positive) before the
  // software zero; the runner applies its own offset (see zero_offset_n()).
  void on_force(const common::ForceSample& s);
  void on_position(const common::PositionSample& p);
  void on_zero_result(bool ok, const std::string& why, std::int64_t now_ns);
  void on_tick(std::int64_t now_ns);
  void on_fault(const std::string& what, std::int64_t now_ns);
  void abort(const std::string& reason, std::int64_t now_ns);

  // Outputs, drained by the caller after every input. A stop is always first.
  std::vector<Action> take_actions();
  std::vector<common::PhaseEvent> take_phase_events();

  common::Phase phase() const { return phase_; }
  Outcome outcome() const { return outcome_; }
  const std::string& abort_reason() const { return abort_reason_; }
  bool finished() const { return outcome_ != Outcome::running; }
  // After an abort, whether the cone should retreat above the contact point (stand_motion.hpp):
  // only when it reached the soil (a contact was found) and the abort was not an instrument
  // fault (on_fault: a port error; an OL frame; the indicator or the stand silent; a stand
  // that did not stop at depth): motion needs a stand that obeys and a force that is watched.
  bool retreat_wanted() const { return outcome_ == Outcome::aborted && contact_found_ && !instrument_fault_; }
  bool contact_found() const { return contact_found_; }
  double contact_travel_mm() const { return contact_travel_mm_; }
  std::int64_t contact_mono_ns() const { return contact_mono_ns_; }
  double zero_offset_n() const { return zero_offset_n_; }
  double depth_mm() const;  // below the contact point (0 before contact)
  double last_travel_mm() const { return last_travel_mm_; }
  // The approach's travel so far, down from its first reading (0 before it), and whether it
  // still runs its fast part (TestMethod::fast_approach_mm); for the live display.
  double approach_travel_mm() const { return approach_travel_mm_; }
  bool in_fast_approach() const { return phase_ == common::Phase::approach && fast_part_; }
  double max_depth_mm() const { return max_depth_mm_; }
  const RunnerConfig& config() const { return cfg_; }

 private:
  void enter(common::Phase p, std::int64_t now_ns);
  // `instrument_fault`: the stand or the indicator cannot be trusted with more motion.
  void fail(const std::string& reason, std::int64_t now_ns, bool instrument_fault = false);
  void check_travel_limits(std::int64_t now_ns);
  void advance_on_position(std::int64_t now_ns);
  void push(ActionKind k, double speed = 0.0) { actions_.push_back({k, speed}); }
  void arm_phase_deadline(double distance_mm, double speed_mm_min, std::int64_t now_ns);
  void begin_approach(std::int64_t now_ns);
  void end_fast_approach_when_covered(std::int64_t now_ns);
  void repeat_stop_if_moving(std::int64_t now_ns);
  void check_phase_deadline(std::int64_t now_ns);
  void finish_software_zero(std::int64_t now_ns);
  double travel_estimate_at(std::int64_t t_ns) const;
  bool at_baseline(std::int64_t now_ns, double force_n);

  RunnerConfig cfg_;
  common::Phase phase_ = common::Phase::idle;
  Outcome outcome_ = Outcome::running;
  std::string abort_reason_;
  bool instrument_fault_ = false;
  std::vector<Action> actions_;
  std::vector<common::PhaseEvent> events_;

  std::int64_t phase_start_ns_ = 0;
  std::int64_t last_force_ns_ = 0;
  std::int64_t last_position_ns_ = 0;
  bool have_position_ = false;
  bool have_prev_position_ = false;
  std::int64_t prev_position_ns_ = 0;
  double prev_travel_mm_ = 0.0;
  double last_travel_mm_ = 0.0;
  double approach_start_travel_mm_ = 0.0;
  bool approach_started_ = false;
  double approach_travel_mm_ = 0.0;
  bool fast_part_ = false;  // the approach's fast part (fast_approach_mm) still runs
  double zero_sum_n_ = 0.0;
  int zero_count_ = 0;
  double zero_offset_n_ = 0.0;
  double last_force_n_ = 0.0;
  bool contact_found_ = false;
  double contact_travel_mm_ = 0.0;
  std::int64_t contact_mono_ns_ = 0;
  double max_depth_mm_ = 0.0;
  // Hold: the crosshead counts as stopped after two readings within kStationaryMm.
  static constexpr double kStationaryMm = 0.005;
  static constexpr std::int64_t kStopTimeoutNs = 2'000'000'000;
  bool stationary_ = false, have_hold_travel_ = false, moved_last_reading_ = true;
  int stationary_readings_ = 0;
  std::int64_t last_stop_ns_ = 0;
  std::int64_t phase_deadline_ns_ = 0;  // 0 = none (zeroing and hold have their own)
  double phase_deadline_s_ = 0.0, phase_distance_mm_ = 0.0, phase_speed_mm_min_ = 0.0;
  double hold_travel_mm_ = 0.0;
  std::deque<std::pair<std::int64_t, double>> baseline_window_;  // (mono ns, force N) back at contact
};

// The peaks so far, for the live display (rig run, rig watch), by the rules of the stored
// results (common::analyse): the compressive peak is the largest force in penetration and
// hold, the adhesive peak the most tensile force in extraction, reported positive (0 when
// the extraction never pulls). Empty until the trial reaches the phase. `force_n` is zeroed.
struct RunningPeaks {
  std::optional<double> compressive_n, adhesive_n;
  void add(common::Phase phase, double force_n) {
    if (phase == common::Phase::penetration || phase == common::Phase::hold)
      compressive_n = compressive_n ? std::max(*compressive_n, force_n) : force_n;
    else if (phase == common::Phase::extraction)
      adhesive_n = std::max(adhesive_n.value_or(0.0), -force_n);
  }
};

// Refuses a method the indicator's frame rate cannot resolve: returns the
// message to show (naming menu 2202), or nothing if the rate is sufficient.
std::optional<std::string> frame_rate_problem(double measured_frames_per_s, const common::TestMethod& m);

// The stand is watched once per travel reading: the depth target, the soft limits and the
// contact extrapolation are all up to one poll interval late. A method whose fastest speed
// covers more than kMaxTravelPerPollMm in one poll interval is refused (message naming
// the speed and the interval that would do), or nothing if the interval is short enough.
inline constexpr double kMaxTravelPerPollMm = 0.5;
std::optional<std::string> stand_poll_problem(double poll_interval_ms, const common::TestMethod& m);

// The travel query period for a phase that moves at `speed_mm_min`: the configured period,
// unless the crosshead needs longer than that to move one display digit (0.01 mm, the
// ESM303's resolution in mm); then once a digit, at most kSlowPollMaxMs apart. A reading
// polled sooner could not show a change: at the paper's 5 mm/min extraction the stand is
// asked 10 times a second instead of 50, 8 um of travel between readings.
inline constexpr double kTravelDigitMm = 0.01;
inline constexpr int kSlowPollMaxMs = 100;
std::chrono::milliseconds travel_poll_interval(std::chrono::milliseconds configured, double speed_mm_min);

// Refuses to zero a reading above `limit_n` (see RunnerConfig::zero_preload_limit_n): the
// message names the force and how to clear it, or nothing if the reading is small enough.
std::optional<std::string> zero_preload_problem(double force_n, double limit_n);

}  // namespace rig::daq
