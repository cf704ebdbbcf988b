#pragma once
#include <cstddef>
#include <vector>

#include "rig/common/phase.hpp"

namespace rig::common {

// One point of a force-displacement curve, physical or simulated.
// displacement_mm: depth of the cone tip below the contact point (positive into the soil).
// force_n: axial force on the cone, compression positive (soil pushing the cone up),
// tension (adhesion) negative.
struct CurveSample {
  double t_s = 0.0;
  double displacement_mm = 0.0;
  double force_n = 0.0;
  Phase phase = Phase::penetration;
};

using Curve = std::vector<CurveSample>;

// Keep at most max_points, preserving each bucket's minimum and maximum force so that
// peaks survive decimation; the first and last samples are always kept.
Curve decimate(const Curve& c, std::size_t max_points);

}  // namespace rig::common
