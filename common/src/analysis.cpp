#include "rig/common/analysis.hpp"

#include <algorithm>

namespace rig::common {

TrialResults analyse(const Curve& c) {
  TrialResults r;
  r.n_samples = c.size();
  const CurveSample* prev = nullptr;
  double min_extraction_force = 0.0;
  for (const auto& s : c) {
    const bool pen = s.phase == Phase::penetration || s.phase == Phase::hold;
    const bool ext = s.phase == Phase::extraction;
    if (pen) {
      if (!r.has_penetration || s.force_n > r.compressive_n) {
        r.compressive_n = s.force_n;
        r.compressive_at_mm = s.displacement_mm;
      }
      r.has_penetration = true;
    }
    if (ext) {
      if (!r.has_extraction || s.force_n < min_extraction_force) {
        min_extraction_force = s.force_n;
        r.adhesive_at_mm = s.displacement_mm;
      }
      r.has_extraction = true;
    }
    // Trapezoidal work within one phase; force in N, displacement in mm -> J.
    if (prev && prev->phase == s.phase && (pen || ext)) {
      double w = 0.5 * (prev->force_n + s.force_n) * (s.displacement_mm - prev->displacement_mm) * 1e-3;
      if (pen) r.penetration_work_j += w;
      else r.extraction_work_j += w;  // F < 0 and d(depth) < 0 while the soil holds the cone
    }
    prev = &s;
  }
  r.adhesive_n = r.has_extraction ? std::max(0.0, -min_extraction_force) : 0.0;
  return r;
}

double adhesive_within_travel(const Curve& c, double start_depth_mm, double travel_mm) {
  double m = 0.0;
  for (const auto& s : c)
    if (s.phase == Phase::extraction && start_depth_mm - s.displacement_mm <= travel_mm) m = std::max(m, -s.force_n);
  return m;
}

}  // namespace rig::common
