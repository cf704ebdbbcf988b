#pragma once
// The physical model both instruments share: the stand's crosshead carries the cone,
// the soil law turns the cone's path into the load-cell force the indicator measures.
#include "rig/emulate/crosshead.hpp"
#include "rig/emulate/soil_law.hpp"

namespace rig::emulate {

class World {
 public:
  World(const CrossheadSettings& stand, const SoilLawParams& soil) : crosshead_(stand), contact_(soil) {}

  // Brings the crosshead to t_s, updates the soil history, returns the true force (N,
  // compression positive). Call it before every change of motion, so that reversal
  // points enter the history exactly (soil_law.hpp).
  double force_at(double t_s) {
    const double travel = crosshead_.advance(t_s);
    force_n_ = contact_.update(travel);
    const double zmax = contact_.max_depth_mm();
    if (zmax > 0.0) {
      if (out_of_soil_) cycle_max_depth_mm_ = 0.0;  // a new penetration begins
      cycle_max_depth_mm_ = std::max(cycle_max_depth_mm_, zmax);
    }
    out_of_soil_ = zmax == 0.0;
    return force_n_;
  }

  Crosshead& crosshead() { return crosshead_; }
  SoilContact& contact() { return contact_; }
  double last_force_n() const { return force_n_; }
  // Deepest point of the current (or, once the tip is out, the last) penetration.
  double cycle_max_depth_mm() const { return cycle_max_depth_mm_; }

 private:
  Crosshead crosshead_;
  SoilContact contact_;
  double force_n_ = 0.0;
  double cycle_max_depth_mm_ = 0.0;
  bool out_of_soil_ = true;
};

}  // namespace rig::emulate
