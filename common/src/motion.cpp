#include "rig/common/motion.hpp"

#include <algorithm>

#include "rig/common/units.hpp"

namespace rig::common {

MotionProfile::MotionProfile(const TestMethod& m)
    : m_(m),
      v_pen_mm_s_(mm_per_min_to_mm_per_s(m.penetration_speed_mm_min)),
      v_ext_mm_s_(mm_per_min_to_mm_per_s(m.extraction_speed_mm_min)) {
  validate(m_);
  t_pen_ = m_.penetration_depth_mm / v_pen_mm_s_;
  t_hold_ = t_pen_ + m_.hold_s;
  t_ext_ = t_hold_ + m_.penetration_depth_mm / v_ext_mm_s_;
}

MotionPoint MotionProfile::at(double t_s) const {
  t_s = std::max(0.0, t_s);
  if (t_s < t_pen_) return {v_pen_mm_s_ * t_s, v_pen_mm_s_, Phase::penetration};
  if (t_s < t_hold_) return {m_.penetration_depth_mm, 0.0, Phase::hold};
  if (t_s < t_ext_)
    return {m_.penetration_depth_mm - v_ext_mm_s_ * (t_s - t_hold_), -v_ext_mm_s_, Phase::extraction};
  return {0.0, 0.0, Phase::done};
}

}  // namespace rig::common
