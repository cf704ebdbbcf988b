#pragma once
// The physical model both instruments share: the stand's crosshead carries the cone,
// the soil law turns the cone's path into the load-cell force the indicator measures.
#include <algorithm>
#include <cstdint>

#include "rig/emulate/crosshead.hpp"
#include "rig/emulate/soil_law.hpp"

namespace rig::emulate {

class World {
 public:
  World(const CrossheadSettings& stand, const SoilLawParams& soil, std::uint64_t seed)
      : crosshead_(stand), contact_(soil, seed) {}

  // Brings the crosshead to t_s, updates the soil history, returns the true force (N,
  // compression positive). Call it before every change of motion (direction or speed), so
  // that reversal points and the speed of each segment enter the history exactly
  // (soil_law.hpp): the crosshead's speed here is still the one it covered the segment at.
  double force_at(double t_s) {
    const double travel = crosshead_.advance(t_s);
    force_n_ = contact_.update(travel, crosshead_.speed_mm_min());
    const double zmax = contact_.max_depth_mm();
    if (zmax > 0.0) {
      if (out_of_soil_) cycle_max_depth_mm_ = 0.0;  // a new penetration begins
      cycle_max_depth_mm_ = std::max(cycle_max_depth_mm_, zmax);
      cycle_penetration_speed_mm_min_ = contact_.penetration_speed_mm_min();
    }
    out_of_soil_ = zmax == 0.0;
    return force_n_;
  }

  Crosshead& crosshead() { return crosshead_; }
  SoilContact& contact() { return contact_; }
  double last_force_n() const { return force_n_; }
  // Deepest point of the current (or, once the tip is out, the last) penetration.
  double cycle_max_depth_mm() const { return cycle_max_depth_mm_; }
  // The speed at which that deepest point was reached.
  double cycle_penetration_speed_mm_min() const { return cycle_penetration_speed_mm_min_; }

 private:
  Crosshead crosshead_;
  SoilContact contact_;
  double force_n_ = 0.0;
  double cycle_max_depth_mm_ = 0.0;
  double cycle_penetration_speed_mm_min_ = SoilLawParams::kRateRefSpeed_mm_min;
  bool out_of_soil_ = true;
};

}  // namespace rig::emulate
