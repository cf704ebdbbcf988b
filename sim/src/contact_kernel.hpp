#pragma once
// The per-contact force evaluation shared by particle–particle and particle–surface
// contacts, in a fixed order: normal spring (EEPA or Hertz), normal damping, tangential
// spring with the Coulomb limit, rolling resistance. Inline: it is the inner loop.
#include <algorithm>
#include <cmath>

#include "rig/sim/contact_laws.hpp"
#include "rig/sim/state.hpp"

namespace rig::sim::detail {

struct ContactInput {
  double nx, ny, nz;     // unit normal, from j (or the surface) towards i
  double delta;          // overlap, m (> 0)
  double vrx, vry, vrz;  // velocity of i's contact point relative to j's, m/s
  double wrx, wry, wrz;  // relative angular velocity ω_i − ω_j, rad/s
  double ri, rj;         // radii (rj <= 0: surface)
  double r_star, m_star; // effective radius and mass
  double e_star, g_star; // effective moduli
  // Precomputed by the caller (per pair, or once per family when monodisperse):
  double sqrt_r;         // √R*
  double k1;             // (4/3) E* √R*
  double kt0;            // tangential stiffness / √δ (EEPA: mult·n·k1; Mindlin: 8 G* √R*)
  double sqrt_mk1;       // √(m* k1)
  double sqrt_mkt0;      // √(m* kt0)
  double inv_ii, inv_ij; // inverse moments of inertia (0 for a surface), rolling cap
  double dt;
};

struct ContactOutput {
  double fx, fy, fz;     // force on i (on j: the opposite)
  double tfx, tfy, tfz;  // tangential force on i (for the torque n × Ft)
  double mrx, mry, mrz;  // rolling torque on i
  double mjx, mjy, mjz;  // rolling torque on j
};

[[gnu::always_inline]] inline void evaluate_contact(const ContactLaw& L, const ContactInput& c, ContactHistory& h,
                             ContactOutput& out) {
  const double sqrt_d = std::sqrt(c.delta);
  const double k1 = c.k1;  // (4/3) E* √R*
  // --- normal spring
  double f_hys, pull_off;
  if (L.model == NormalModel::eepa) {
    if (!h.active) h.normal = EepaState{};
    const EepaForce f = eepa_spring(L, k1, c.ri, c.rj, c.delta, h.normal);
    f_hys = f.force_n;
    pull_off = f.pull_off_n;
  } else {
    f_hys = k1 * c.delta * sqrt_d;
    pull_off = 0.0;
  }
  if (!h.active) { h.sx = h.sy = h.sz = 0.0; h.active = true; }
  // --- normal damping: c_n = γ √(m* k1) δ^((n−1)/2) (contact_laws.hpp, damping.cpp)
  const double vn = c.vrx * c.nx + c.vry * c.ny + c.vrz * c.nz;  // > 0 separating
  const double dpow = L.n_is_three_halves || L.model == NormalModel::hertz_mindlin
                          ? std::sqrt(sqrt_d)
                          : std::pow(c.delta, 0.5 * (L.n - 1.0));
  const double cn = L.damping_gamma * c.sqrt_mk1 * dpow;
  const double fn = f_hys - cn * vn;
  // --- tangential spring (shear displacement s, kept in the tangent plane)
  const double vtx = c.vrx - vn * c.nx, vty = c.vry - vn * c.ny, vtz = c.vrz - vn * c.nz;
  {  // rotate the spring into the current tangent plane (projection; second-order loss)
    const double sn = h.sx * c.nx + h.sy * c.ny + h.sz * c.nz;
    h.sx -= sn * c.nx; h.sy -= sn * c.ny; h.sz -= sn * c.nz;
  }
  h.sx += vtx * c.dt; h.sy += vty * c.dt; h.sz += vtz * c.dt;
  // EEPA: k_t = multiplier × tangent of the loading curve, n k1 δ^(n−1) (Thakur et al. 2014
  // use k_t = multiplier × k1 for n = 1, which this reduces to); Mindlin: 8 G* √(R* δ).
  const bool half = L.n_is_three_halves || L.model == NormalModel::hertz_mindlin;
  const double kt = c.kt0 * (half ? sqrt_d : std::pow(c.delta, L.n - 1.0));
  // EDEM-style tangential damping 2√(5/6) β √(m* k_t).
  const double ct = 2.0 * 0.9128709291752769 * L.tangential_beta * c.sqrt_mkt0 *
                    (half ? dpow : std::sqrt(kt / c.kt0));
  double ftx = -kt * h.sx - ct * vtx, fty = -kt * h.sy - ct * vty, ftz = -kt * h.sz - ct * vtz;
  // Coulomb limit μ (F_n + adhesion): the spring force measured from the most tensile force
  // the contact can carry (|f0| + (3/2)πΔγa), never negative (paper eq. 4).
  const double limit = L.friction * std::max(0.0, f_hys + pull_off);
  const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  if (ft2 > limit * limit) {
    const double k = ft2 > 0.0 ? limit / std::sqrt(ft2) : 0.0;
    ftx *= k; fty *= k; ftz *= k;
    if (kt > 0.0) { h.sx = -ftx / kt; h.sy = -fty / kt; h.sz = -ftz / kt; }
  }
  out.fx = fn * c.nx + ftx;
  out.fy = fn * c.ny + fty;
  out.fz = fn * c.nz + ftz;
  out.tfx = ftx; out.tfy = fty; out.tfz = ftz;
  // --- rolling resistance: T_i = −μr |F_n,hys| R_i ω̂ (paper eq. 5; EDEM's constant
  // directional torque), ω̂ the direction of the relative rotation ω_i − ω_j, F_n the spring
  // force without damping, R_i the particle's radius. Capped so that the pair of torques
  // cannot reverse the relative rotation within one step (no chatter at rest).
  out.mrx = out.mry = out.mrz = out.mjx = out.mjy = out.mjz = 0.0;
  if (L.rolling_friction > 0.0) {
    const double w2 = c.wrx * c.wrx + c.wry * c.wry + c.wrz * c.wrz;
    if (w2 > 0.0) {
      const double w = std::sqrt(w2);
      double unit = L.rolling_friction * std::abs(f_hys);
      const double rate = unit * c.dt * (c.ri * c.inv_ii + (c.rj > 0 ? c.rj * c.inv_ij : 0.0));
      if (rate > w) unit *= w / rate;
      const double ki = -unit * c.ri / w;
      out.mrx = ki * c.wrx; out.mry = ki * c.wry; out.mrz = ki * c.wrz;
      if (c.rj > 0) {
        const double kj = unit * c.rj / w;
        out.mjx = kj * c.wrx; out.mjy = kj * c.wry; out.mjz = kj * c.wrz;
      }
    }
  }
}

}  // namespace rig::sim::detail
