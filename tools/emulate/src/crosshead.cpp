#include "rig/emulate/crosshead.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rig::emulate {

char direction_letter(Direction d) {
  switch (d) {
    case Direction::up: return 'U';
    case Direction::down: return 'D';
    case Direction::stopped: return 'S';
  }
  return 'S';
}

std::string_view to_string(Direction d) {
  switch (d) {
    case Direction::up: return "up";
    case Direction::down: return "down";
    case Direction::stopped: return "stopped";
  }
  return "stopped";
}

void CrossheadSettings::validate() const {
  if (!(programmed_speed_mm_min >= kMinSpeed_mm_min && programmed_speed_mm_min <= kMaxSpeed_mm_min))
    throw std::invalid_argument("stand: 'stand-speed' must be 0.5-1100 mm/min (ESM303 range)");
  if (!(lower_limit_mm < upper_limit_mm))
    throw std::invalid_argument("stand: 'lower-limit-mm' must be below 'upper-limit-mm'");
  if (std::fabs(lower_limit_mm) > 999.99 || std::fabs(upper_limit_mm) > 999.99)
    throw std::invalid_argument("stand: limits must fit the NNN.NN command format (|limit| <= 999.99 mm)");
}

Crosshead::Crosshead(const CrossheadSettings& s)
    : speed_mm_min_(s.programmed_speed_mm_min),
      programmed_speed_mm_min_(s.programmed_speed_mm_min),
      lower_mm_(s.lower_limit_mm),
      upper_mm_(s.upper_limit_mm) {
  s.validate();
}

double Crosshead::advance(double t_s) {
  if (!started_) {
    started_ = true;
    t_s_ = t_s;
  }
  if (t_s > t_s_) {
    if (dir_ != Direction::stopped) {
      const double sign = dir_ == Direction::up ? 1.0 : -1.0;
      abs_mm_ += sign * speed_mm_min_ / 60.0 * (t_s - t_s_);
      stop_if_beyond_limit();
    }
    t_s_ = t_s;
  }
  return abs_mm_;
}

void Crosshead::stop_if_beyond_limit() {
  const double shown = abs_mm_ - zero_offset_mm_;
  if (dir_ == Direction::down && shown <= lower_mm_) {
    abs_mm_ = lower_mm_ + zero_offset_mm_;  // the stand stops exactly at its limit
    dir_ = Direction::stopped;
    at_limit_ = true;
  } else if (dir_ == Direction::up && shown >= upper_mm_) {
    abs_mm_ = upper_mm_ + zero_offset_mm_;
    dir_ = Direction::stopped;
    at_limit_ = true;
  }
}

void Crosshead::move(Direction d, double t_s) {
  advance(t_s);
  dir_ = d;
  at_limit_ = false;
  stop_if_beyond_limit();  // already at the limit it is moving towards: stays put
}

void Crosshead::set_speed_mm_min(double v, double t_s) {
  advance(t_s);
  speed_mm_min_ = std::clamp(v, CrossheadSettings::kMinSpeed_mm_min, CrossheadSettings::kMaxSpeed_mm_min);
}

void Crosshead::use_programmed_speed(double t_s) { set_speed_mm_min(programmed_speed_mm_min_, t_s); }

void Crosshead::zero_travel(double t_s) {
  advance(t_s);
  zero_offset_mm_ = abs_mm_;
}

void Crosshead::set_lower_limit_mm(double v, double t_s) {
  advance(t_s);
  lower_mm_ = v;
  stop_if_beyond_limit();
}

void Crosshead::set_upper_limit_mm(double v, double t_s) {
  advance(t_s);
  upper_mm_ = v;
  stop_if_beyond_limit();
}

}  // namespace rig::emulate
