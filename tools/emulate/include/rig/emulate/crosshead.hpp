#pragma once
// The stand's crosshead: integrates the commanded speed over (monotonic) time, stops
// itself at the soft travel limits. Travel is positive up, negative down (Mark-10).
// Instantaneous start and stop: the ESM303 accelerates in a few ms, below the
// resolution that matters for a 5-500 mm/min test.
#include <string_view>

namespace rig::emulate {

enum class Direction { up, down, stopped };
char direction_letter(Direction d);  // 'U', 'D', 'S' (status reply of `p`)
std::string_view to_string(Direction d);

struct CrossheadSettings {
  double programmed_speed_mm_min = 100.0;  // the stand's own speed setting (`o` selects it)
  double lower_limit_mm = -100.0;          // soft limits in displayed travel (`g`, `h`)
  double upper_limit_mm = 100.0;
  // ESM303 speed range: 0.5-1100 mm/min; commanded speeds are clamped to it.
  static constexpr double kMinSpeed_mm_min = 0.5;
  static constexpr double kMaxSpeed_mm_min = 1100.0;
  void validate() const;
};

class Crosshead {
 public:
  explicit Crosshead(const CrossheadSettings& s);

  // Brings the state to time t_s (non-decreasing) and returns the absolute travel
  // (from the power-on zero, what the soil law uses).
  double advance(double t_s);

  void move(Direction d, double t_s);
  void set_speed_mm_min(double v, double t_s);   // `e`; takes effect immediately
  void use_programmed_speed(double t_s);         // `o`
  void zero_travel(double t_s);                  // `z`: displayed travel becomes 0
  void set_lower_limit_mm(double v, double t_s); // `g`
  void set_upper_limit_mm(double v, double t_s); // `h`

  double displayed_travel_mm(double t_s) { return advance(t_s) - zero_offset_mm_; }
  double absolute_travel_mm() const { return abs_mm_; }
  double displayed_travel_now_mm() const { return abs_mm_ - zero_offset_mm_; }
  Direction direction() const { return dir_; }
  double speed_mm_min() const { return speed_mm_min_; }
  double lower_limit_mm() const { return lower_mm_; }
  double upper_limit_mm() const { return upper_mm_; }
  bool stopped_at_limit() const { return at_limit_; }

 private:
  void stop_if_beyond_limit();

  double speed_mm_min_;
  double programmed_speed_mm_min_;
  double lower_mm_, upper_mm_;
  double abs_mm_ = 0.0;
  double zero_offset_mm_ = 0.0;
  double t_s_ = 0.0;
  bool started_ = false;
  Direction dir_ = Direction::stopped;
  bool at_limit_ = false;
};

}  // namespace rig::emulate
