#pragma once
#include <cstddef>

#include "rig/common/curve.hpp"

namespace rig::common {

// Results of one trial, recomputed from the raw samples (paper §2.3, §2.6):
// compressive force = the maximum axial force during penetration (and hold);
// adhesive force = the magnitude of the most tensile (most negative) force during
// extraction, reported positive as the paper does (0 if the force never went tensile).
struct TrialResults {
  std::size_t n_samples = 0;
  bool has_penetration = false;
  bool has_extraction = false;
  double compressive_n = 0.0;
  double compressive_at_mm = 0.0;
  double adhesive_n = 0.0;
  double adhesive_at_mm = 0.0;
  // Work of penetration: integral of F d(depth) over penetration, J (N*m).
  double penetration_work_j = 0.0;
  // Work of extraction done by the stand against adhesion: integral of F d(depth) over
  // extraction, where depth decreases; positive when the soil holds the cone (F < 0).
  double extraction_work_j = 0.0;
};

TrialResults analyse(const Curve& c);

// The adhesive force over the first `travel_mm` of the extraction only: the largest tension
// (−force, >= 0) among extraction samples at most travel_mm above `start_depth_mm` (the
// depth the extraction starts from). What a twin run whose extraction stops after
// travel_mm would record (sim/README.md "Extraction window and speed-up").
double adhesive_within_travel(const Curve& c, double start_depth_mm, double travel_mm);

}  // namespace rig::common
