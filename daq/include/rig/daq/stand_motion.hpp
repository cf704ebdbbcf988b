#pragma once
// Motion of the stand outside a trial: `rig stand up|down|jog|return` and the retreat
// after an aborted trial. Like the trial runner, a pure state machine: the daemon feeds it
// travel readings, force readings and clock ticks, and executes the actions it returns
// (trial_runner.hpp's Action) at once. One move: set the speed, drive in one direction
// until the target travel (a jog, a return) or, for a continuous move, until stopped, a
// soft limit or kContinuousMotionNs; then stop, repeated every kStopRepeatNs until two
// travel readings agree. Watched all along (any one stops the move and ends it as a fault):
// the soft limits, the force (below), no force frame or no travel reading for the
// configured timeouts, and the move's time bound.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rig/daq/trial_runner.hpp"

namespace rig::daq {

struct MotionWatch {
  // Absolute stand travel limits (up positive), as RunnerConfig's.
  double soft_lower_mm = -80.0;
  double soft_upper_mm = 80.0;
  // Moving up: tension beyond this stops (a cone stuck in the soil pulling the specimen):
  // the method's force_limit_n. Compression falls as the cone rises and is not a stop.
  double tension_limit_n = 882.6;
  // Moving down: compression beyond this stops. Manual motion positions a clear cone, it
  // does not penetrate: rigd sets [safety] zero_preload_limit_n (19.62 N, 2 % of the
  // 981 N load cell), the force a cone in the soil shows.
  double compression_limit_n = 0.02 * 981.0;
  std::int64_t indicator_timeout_ns = 500'000'000;
  std::int64_t stand_timeout_ns = 500'000'000;
};

struct MotionOrder {
  bool up = true;
  double speed_mm_min = 20.0;
  // Stop when the travel reaches this (a jog, a return); none = continuous, until stopped,
  // the soft limit in the direction of motion, or kContinuousMotionNs.
  std::optional<double> target_mm;
};

// A continuous move (`rig stand up|down`) ends by itself after this: someone who forgets
// the stop does not drive the cone to the soft limit unattended (60 s = 20 mm at 20 mm/min).
inline constexpr std::int64_t kContinuousMotionNs = 60'000'000'000;

enum class MotionState { moving, stopping, done };
enum class MotionEnd {
  none,     // not done yet
  reached,  // the target (or, continuous, the soft limit or the time bound)
  stopped,  // stop() from outside (`rig stand stop`, `rig abort`)
  fault     // a watch tripped; reason() says which
};

class StandMotion {
 public:
  // `travel_mm`: the last travel reading (the start); `now_ns`: host monotonic clock.
  StandMotion(MotionWatch watch, MotionOrder order, double travel_mm, std::int64_t now_ns);

  void start(std::int64_t now_ns);  // set_speed, then move_up / move_down
  void on_position(double travel_mm, std::int64_t now_ns);
  // `force_n`: compression positive, as the trial runner's (zeroed or not: the caller's
  // choice); `overload`: an OL frame.
  void on_force(double force_n, bool overload, std::int64_t now_ns);
  void on_tick(std::int64_t now_ns);
  void stop(const std::string& why, std::int64_t now_ns);   // ends as `stopped`
  void fault(const std::string& why, std::int64_t now_ns);  // an instrument fault: ends as `fault`

  std::vector<Action> take_actions();

  MotionState state() const { return state_; }
  bool done() const { return state_ == MotionState::done; }
  MotionEnd end() const { return end_; }
  const std::string& reason() const { return reason_; }  // why it ended ("" while moving)
  const MotionOrder& order() const { return order_; }
  double start_travel_mm() const { return start_travel_mm_; }
  double travel_mm() const { return travel_mm_; }
  double moved_mm() const { return travel_mm_ - start_travel_mm_; }  // up positive
  double force_n() const { return force_n_; }
  double deadline_s() const { return deadline_s_; }

 private:
  void begin_stop(MotionEnd end, const std::string& why, std::int64_t now_ns);
  void finish(std::int64_t now_ns);
  void check_travel(std::int64_t now_ns);

  MotionWatch watch_;
  MotionOrder order_;
  MotionState state_ = MotionState::moving;
  MotionEnd end_ = MotionEnd::none;
  std::string reason_;
  std::vector<Action> actions_;
  double start_travel_mm_ = 0.0, travel_mm_ = 0.0, force_n_ = 0.0;
  std::int64_t last_position_ns_ = 0, last_force_ns_ = 0, deadline_ns_ = 0, last_stop_ns_ = 0;
  std::int64_t stop_started_ns_ = 0;
  double deadline_s_ = 0.0;
  // Stopping: at rest after two readings within kStationaryMm of each other.
  static constexpr double kStationaryMm = 0.005;
  static constexpr std::int64_t kStopTimeoutNs = 2'000'000'000;
  bool have_stop_ref_ = false, moved_last_reading_ = true;
  int stationary_readings_ = 0;
  double stop_ref_mm_ = 0.0;
};

// Refuses a move that starts at or beyond the soft limit in its direction, a target
// outside the soft limits, or a speed outside 0.5..kMaxManualSpeedMmMin: the message, or
// nothing if the order is fine.
inline constexpr double kMaxManualSpeedMmMin = 300.0;
std::optional<std::string> motion_problem(const MotionWatch& w, const MotionOrder& o, double travel_mm);

// A start with the crosshead more than kBelowContactToleranceMm below the last trial's
// contact point: the cone may sit in the soil (after an abort whose retreat could not run,
// the stand's keypad). 0.5 mm is well above the contact's detection error (< 0.1 mm at
// 20 mm/min, one 0.01 mm display digit of travel) and small against a 30 mm penetration.
// The message names the travel, the contact and the fix (`rig stand return`).
inline constexpr double kBelowContactToleranceMm = 0.5;
std::optional<std::string> below_contact_problem(double travel_mm, std::optional<double> contact_travel_mm);

}  // namespace rig::daq
