#pragma once
// Particle arrays (structure of arrays: the inner loops stream them) and contact histories.
#include <cstdint>
#include <vector>

#include "rig/sim/contact_laws.hpp"

namespace rig::sim {

// Per-contact history: EEPA normal state, the tangential spring (shear displacement), the
// rolling spring (torque) and the viscous overstress.
struct ContactHistory {
  EepaState normal;         // the normal law's history (EEPA; Hertz has none)
  ShearDisplacement shear;  // the tangential spring's
  RollingSpring roll;       // the rolling spring's (RollingModel::elastic_plastic)
  double overstress_n = 0.0;  // the overstress arm's force, N (ContactParams::overstress_ratio > 0)
  bool active = false;  // in contact at the last evaluation (dropped at separation)
};

// One entry of the pair list (i < j), sorted by (i, j); history survives list rebuilds.
struct PairEntry {
  std::uint32_t i = 0, j = 0;
  ContactHistory h;
};

struct Particles {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  std::vector<double> r, m, inv_m, inv_i;
  std::size_t size() const { return r.size(); }
  void resize(std::size_t n);
};

// Everything needed to continue a simulation: what a settled Bed keeps.
struct Snapshot {
  Particles p;
  double density_kg_m3 = 0.0;
  std::vector<PairEntry> pairs;                // active contacts only
  std::vector<ContactHistory> base, wall, tool;  // one per particle
  double time_s = 0.0;
};

}  // namespace rig::sim
