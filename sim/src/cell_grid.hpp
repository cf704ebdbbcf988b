#pragma once
// The linked-cell grid of the Verlet list build (Simulation::build_list): cubic cells of
// 2 r_max + skin over the bounding box of the particles' finite positions, so every pair
// within r_i + r_j + skin lies in neighbouring cells. Internal to rig_sim.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "rig/sim/state.hpp"

namespace rig::sim::detail {

struct CellGrid {
  double xlo = 0, ylo = 0, zlo = 0, cell = 1;
  long nx = 1, ny = 1, nz = 1;

  std::size_t count() const { return static_cast<std::size_t>(nx * ny * nz); }
  // Cell coordinate along one axis. A non-finite v (a run that blew up; run_on_bed refuses
  // it at the end) goes to cell 0 and meets nothing there (NaN distances compare false): no
  // NaN may reach a float-to-integer conversion (UB).
  static long axis_index(double v, double lo, double cell, long nd) {
    const double c = (v - lo) / cell;
    if (!(c >= 0.0)) return 0L;  // NaN (and, never for finite v, below the box)
    if (c >= static_cast<double>(nd - 1)) return nd - 1;
    return static_cast<long>(c);
  }
  long of(double x, double y, double z) const {
    return (axis_index(z, zlo, cell, nz) * ny + axis_index(y, ylo, cell, ny)) * nx + axis_index(x, xlo, cell, nx);
  }
};

inline CellGrid cell_grid_over(const Particles& p, double skin_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double rmax = 0, xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf, zlo = kInf, zhi = -kInf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rmax = std::max(rmax, p.r[i]);
    if (!(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]))) continue;
    xlo = std::min(xlo, p.x[i]); xhi = std::max(xhi, p.x[i]);
    ylo = std::min(ylo, p.y[i]); yhi = std::max(yhi, p.y[i]);
    zlo = std::min(zlo, p.z[i]); zhi = std::max(zhi, p.z[i]);
  }
  if (!(xlo <= xhi)) xlo = xhi = ylo = yhi = zlo = zhi = 0.0;  // no finite particle at all
  CellGrid g;
  g.cell = 2.0 * rmax + skin_m;
  auto dim = [&](double lo, double hi) { return std::clamp(static_cast<long>((hi - lo) / g.cell) + 1, 1L, 512L); };
  g.xlo = xlo, g.ylo = ylo, g.zlo = zlo;
  g.nx = dim(xlo, xhi), g.ny = dim(ylo, yhi), g.nz = dim(zlo, zhi);
  return g;
}

}  // namespace rig::sim::detail
