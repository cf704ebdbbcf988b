#pragma once
// The per-contact bodies of Simulation's force loops, shared by the serial loops
// (simulation.cpp) and the threaded ones (simulation_threads.cpp), so that both do the same
// arithmetic in the same order: the threaded run is the serial one bit for bit.
#include <cstdint>

#include "contact_kernel.hpp"
#include "rig/sim/simulation.hpp"

namespace rig::sim {
namespace detail {

// One particle–particle contact's result: the force on i (on j the opposite) and the two
// particles' torques (tangential force and rolling resistance).
struct PairForce {
  double fx, fy, fz;
  double tix, tiy, tiz;
  double tjx, tjy, tjz;
};

}  // namespace detail

// Family constants of a monodisperse bed (R* = r/2, m* = m/2), with E*, G* and dt.
template <class Model>
inline void Simulation::pair_family_constants(const Model& model, detail::ContactInput& c) const {
  c.dt = cfg_.dt_s;
  c.e_star = estar_pp_;
  c.g_star = gstar_pp_;
  if (uniform_ && p_.size() > 0) detail::pair_constants(c, model, 0.5 * p_.r[0], 0.5 * p_.m[0]);
}

template <class Model>
[[gnu::always_inline]] inline bool Simulation::pair_force(const Model& model, PairEntry& e, detail::ContactInput& c,
                                                          bool mono, detail::PairForce& f) {
  const double *x = p_.x.data(), *y = p_.y.data(), *z = p_.z.data();
  const double *vx = p_.vx.data(), *vy = p_.vy.data(), *vz = p_.vz.data();
  const double *wx = p_.wx.data(), *wy = p_.wy.data(), *wz = p_.wz.data();
  const double* r = p_.r.data();
  const std::uint32_t i = e.i, j = e.j;
  const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
  const double rs = r[i] + r[j];
  const double d2 = fused::dot3(dx, dy, dz, dx, dy, dz);
  if (d2 >= rs * rs) {  // separated: history dropped
    if (e.h.active) e.h.active = false;
    return false;
  }
  const double d = std::sqrt(d2);
  const double inv_d = 1.0 / d;
  c.nx = dx * inv_d; c.ny = dy * inv_d; c.nz = dz * inv_d;
  c.delta = rs - d;
  const double li = r[i] - 0.5 * c.delta, lj = r[j] - 0.5 * c.delta;
  // contact-point velocities: v + ω × l, with l = −li n for i, +lj n for j
  using fused::mul_add, fused::mul_sub_mul;
  const double ax = mul_sub_mul(wy[i], c.nz, wz[i], c.ny), ay = mul_sub_mul(wz[i], c.nx, wx[i], c.nz),
               az = mul_sub_mul(wx[i], c.ny, wy[i], c.nx);  // ω_i × n
  const double bx = mul_sub_mul(wy[j], c.nz, wz[j], c.ny), by = mul_sub_mul(wz[j], c.nx, wx[j], c.nz),
               bz = mul_sub_mul(wx[j], c.ny, wy[j], c.nx);  // ω_j × n
  c.vrx = mul_add(-lj, bx, mul_add(-li, ax, vx[i]) - vx[j]);
  c.vry = mul_add(-lj, by, mul_add(-li, ay, vy[i]) - vy[j]);
  c.vrz = mul_add(-lj, bz, mul_add(-li, az, vz[i]) - vz[j]);
  c.wrx = wx[i] - wx[j]; c.wry = wy[i] - wy[j]; c.wrz = wz[i] - wz[j];
  c.ri = r[i]; c.rj = r[j];
  if (!mono) detail::pair_constants(c, model, r[i] * r[j] / rs, p_.m[i] * p_.m[j] / (p_.m[i] + p_.m[j]));
  c.inv_ii = p_.inv_i[i]; c.inv_ij = p_.inv_i[j];
  detail::ContactOutput o;
  detail::evaluate_contact(model, c, e.h, o);
  f.fx = o.fx; f.fy = o.fy; f.fz = o.fz;
  // torque = l × Ft: i: (−li n) × Ft, j: (lj n) × (−Ft) = −lj n × Ft
  const double nxf = mul_sub_mul(c.ny, o.tfz, c.nz, o.tfy), nyf = mul_sub_mul(c.nz, o.tfx, c.nx, o.tfz),
               nzf = mul_sub_mul(c.nx, o.tfy, c.ny, o.tfx);
  f.tix = mul_add(-li, nxf, o.roll.mrx); f.tiy = mul_add(-li, nyf, o.roll.mry); f.tiz = mul_add(-li, nzf, o.roll.mrz);
  f.tjx = mul_add(-lj, nxf, o.roll.mjx); f.tjy = mul_add(-lj, nyf, o.roll.mjy); f.tjz = mul_add(-lj, nzf, o.roll.mjz);
  return true;
}

// One particle against a surface moving at (svx, svy, svz): R* = R, m* = m (constants `k`
// when the bed is monodisperse), E*, G* of soil and steel already in `c`.
template <class Model>
[[gnu::always_inline]] inline void Simulation::surface_contact(std::size_t i, const Model& model,
                                                               const detail::ContactInput& k, detail::ContactInput& c,
                                                               ContactHistory& h, double nx, double ny, double nz,
                                                               double delta, double svx, double svy, double svz) {
  const double* r = p_.r.data();
  const double *wx = p_.wx.data(), *wy = p_.wy.data(), *wz = p_.wz.data();
  c.nx = nx; c.ny = ny; c.nz = nz;
  c.delta = delta;
  const double li = r[i] - delta;
  using fused::mul_add, fused::mul_sub_mul;
  const double ax = mul_sub_mul(wy[i], nz, wz[i], ny), ay = mul_sub_mul(wz[i], nx, wx[i], nz),
               az = mul_sub_mul(wx[i], ny, wy[i], nx);
  c.vrx = mul_add(-li, ax, p_.vx[i]) - svx;
  c.vry = mul_add(-li, ay, p_.vy[i]) - svy;
  c.vrz = mul_add(-li, az, p_.vz[i]) - svz;
  c.wrx = wx[i]; c.wry = wy[i]; c.wrz = wz[i];
  c.ri = r[i];
  if (uniform_) {
    c.r_star = k.r_star; c.m_star = k.m_star; c.sqrt_r = k.sqrt_r; c.k1 = k.k1; c.kt0 = k.kt0;
    c.sqrt_mk1 = k.sqrt_mk1; c.sqrt_mkt0 = k.sqrt_mkt0;
  } else {
    detail::pair_constants(c, model, r[i], p_.m[i]);
  }
  c.inv_ii = p_.inv_i[i];
  detail::ContactOutput o;
  detail::evaluate_contact(model, c, h, o);
  p_.fx[i] += o.fx; p_.fy[i] += o.fy; p_.fz[i] += o.fz;
  const double nxf = mul_sub_mul(ny, o.tfz, nz, o.tfy), nyf = mul_sub_mul(nz, o.tfx, nx, o.tfz),
               nzf = mul_sub_mul(nx, o.tfy, ny, o.tfx);
  p_.tx[i] += mul_add(-li, nxf, o.roll.mrx); p_.ty[i] += mul_add(-li, nyf, o.roll.mry);
  p_.tz[i] += mul_add(-li, nzf, o.roll.mrz);
}

// E*, G* of soil on steel and dt in `c`; the per-family constants (R* = R, m* = m) in `kpc`
// and `kpt` when the bed is monodisperse.
template <class ContainerModel, class ToolModel>
inline void Simulation::surface_family_constants(const ContainerModel& pc, const ToolModel& pt,
                                                 detail::ContactInput& c, detail::ContactInput& kpc,
                                                 detail::ContactInput& kpt) const {
  c = detail::ContactInput{};  // zeroed: every field used is set below (silences -Wmaybe-uninitialized)
  c.dt = cfg_.dt_s;
  c.e_star = estar_pw_;
  c.g_star = gstar_pw_;
  c.rj = 0.0;
  c.inv_ij = 0.0;
  kpc = c;
  kpt = c;
  if (uniform_ && p_.size() > 0) {
    detail::pair_constants(kpc, pc, p_.r[0], p_.m[0]);
    detail::pair_constants(kpt, pt, p_.r[0], p_.m[0]);
  }
}

// Base, wall (family particle_container) and tool (particle_tool) on particle i.
template <class ContainerModel, class ToolModel>
[[gnu::always_inline]] inline bool Simulation::surfaces_of(std::size_t i, const ContainerModel& pc,
                                                           const ToolModel& pt, const detail::ContactInput& kpc,
                                                           const detail::ContactInput& kpt, detail::ContactInput& c,
                                                           double& dfz_tool) {
  const double *x = p_.x.data(), *y = p_.y.data(), *z = p_.z.data(), *r = p_.r.data();
  if (cfg_.base) {
    if (z[i] < r[i]) surface_contact(i, pc, kpc, c, base_h_[i], 0.0, 0.0, 1.0, r[i] - z[i], 0.0, 0.0, 0.0);
    else base_h_[i].active = false;
  }
  const double rw = cfg_.wall_radius_m;
  if (rw > 0.0) {
    const double rho2 = fused::mul_add(x[i], x[i], y[i] * y[i]);
    const double lim = rw - r[i];
    if (rho2 > lim * lim && rho2 > 0.0) {
      const double rho = std::sqrt(rho2);
      const double inv = 1.0 / rho;
      surface_contact(i, pc, kpc, c, wall_h_[i], -x[i] * inv, -y[i] * inv, 0.0, r[i] - (rw - rho), 0.0, 0.0, 0.0);
    } else {
      wall_h_[i].active = false;
    }
  }
  if (!tool_) return false;
  if (tool_->may_touch(x[i], y[i], z[i], r[i])) {
    const SurfacePoint s = tool_->closest(x[i], y[i], z[i]);
    if (s.dist_m < r[i]) {
      const double f0z = p_.fz[i];
      surface_contact(i, pt, kpt, c, tool_h_[i], s.nx, s.ny, s.nz, r[i] - s.dist_m, 0.0, 0.0, tool_vz_);
      dfz_tool = p_.fz[i] - f0z;
      return true;
    }
  }
  tool_h_[i].active = false;
  return false;
}

}  // namespace rig::sim
