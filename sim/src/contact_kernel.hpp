#pragma once
// The per-contact force evaluation shared by particle–particle and particle–surface
// contacts, in a fixed order: normal spring, normal damping, tangential spring with the
// Coulomb limit, rolling resistance (the sub-models of rig/sim/contact/). A template on the
// family's model, always inlined: it is the inner loop.
#include <cmath>

#include "rig/sim/contact/fused.hpp"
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
  double kt0;            // tangential stiffness / δ^(n−1) (EEPA: mult·n·k1; Mindlin: 8 G* √R*)
  double sqrt_mk1;       // √(m* k1)
  double sqrt_mkt0;      // √(m* kt0)
  double inv_ii, inv_ij; // inverse moments of inertia (0 for a surface), rolling cap
  double dt;
};

struct ContactOutput {
  double fx, fy, fz;     // force on i (on j: the opposite)
  double tfx, tfy, tfz;  // tangential force on i (for the torque n × Ft)
  contact::RollingTorques roll;
};

// Per-contact constants that depend only on the two bodies (radii, masses) and the family;
// c.e_star and c.g_star must be set.
template <class Normal>
[[gnu::always_inline]] inline void pair_constants(ContactInput& c, const ContactModel<Normal>& M, double r_star,
                                                  double m_star) {
  c.r_star = r_star;
  c.m_star = m_star;
  c.sqrt_r = std::sqrt(r_star);
  c.k1 = 4.0 / 3.0 * c.e_star * c.sqrt_r;
  c.kt0 = M.normal.tangential_stiffness0(c.k1, c.g_star, c.sqrt_r);
  c.sqrt_mk1 = std::sqrt(m_star * c.k1);
  c.sqrt_mkt0 = std::sqrt(m_star * c.kt0);
}

template <class Normal>
[[gnu::always_inline]] inline void evaluate_contact(const ContactModel<Normal>& M, const ContactInput& c,
                                                    ContactHistory& h, ContactOutput& out) {
  const double sqrt_d = std::sqrt(c.delta);
  if (!h.active) M.normal.start(h.normal);
  const double delta_prev = h.normal.delta_prev;
  contact::NormalForce f = M.normal.force(c.k1, c.ri, c.rj, c.delta, sqrt_d, h.normal);
  if (!h.active) {
    h.shear = ShearDisplacement{};
    h.roll = RollingSpring{};
    h.overstress_n = 0.0;
    h.active = true;
  }
  if (M.overstress.active())
    f.force_n += M.overstress.advance(h.overstress_n, c.k1, M.normal.power_change(c.delta, delta_prev));
  const double vn = fused::dot3(c.vrx, c.vry, c.vrz, c.nx, c.ny, c.nz);  // > 0 separating
  const double dpow = M.normal.damping_power(c.delta, sqrt_d);
  const double fn = M.damping.normal_force(f.force_n, c.sqrt_mk1, dpow, vn);
  const double kt = c.kt0 * M.normal.tangent_power(c.delta, sqrt_d);
  const double ct_scale = M.normal.tangent_damping_power(dpow, kt, c.kt0);
  const contact::TangentialForce ft = M.tangential.force(h.shear, c.nx, c.ny, c.nz, c.vrx, c.vry, c.vrz, vn, c.dt,
                                                         kt, c.sqrt_mkt0, ct_scale, f.force_n, f.pull_off_n);
  out.fx = fused::mul_add(fn, c.nx, ft.x);
  out.fy = fused::mul_add(fn, c.ny, ft.y);
  out.fz = fused::mul_add(fn, c.nz, ft.z);
  out.tfx = ft.x; out.tfy = ft.y; out.tfz = ft.z;
  M.rolling.torque(out.roll, h.roll, c.nx, c.ny, c.nz, c.wrx, c.wry, c.wrz, f.force_n, kt, c.r_star, c.ri, c.rj, c.inv_ii,
                   c.inv_ij, c.dt);
}

}  // namespace rig::sim::detail
