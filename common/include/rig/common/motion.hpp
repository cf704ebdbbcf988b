#pragma once
#include "rig/common/method.hpp"
#include "rig/common/phase.hpp"

namespace rig::common {

// The kinematic path of the cone from the contact point, as the stand drives it:
// down to the depth at the penetration speed, optional hold, back up to the contact
// point at the extraction speed. Depth is positive into the soil, in mm.
// The DEM twin moves its tool along this path; the daemon commands the same speeds.
struct MotionPoint {
  double depth_mm = 0.0;
  double velocity_mm_s = 0.0;  // d(depth)/dt: positive while penetrating
  Phase phase = Phase::penetration;
};

class MotionProfile {
 public:
  explicit MotionProfile(const TestMethod& m);

  MotionPoint at(double t_s) const;  // t measured from contact; clamps past the end
  double penetration_end_s() const { return t_pen_; }
  double hold_end_s() const { return t_hold_; }
  double extraction_end_s() const { return t_ext_; }
  double duration_s() const { return t_ext_; }
  const TestMethod& method() const { return m_; }

 private:
  TestMethod m_;
  double v_pen_mm_s_, v_ext_mm_s_;
  double t_pen_, t_hold_, t_ext_;
};

}  // namespace rig::common
