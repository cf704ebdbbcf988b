#pragma once
// Rolling resistance with the paper's limit T = μr |f_hys| R (§2.4, eq. 5), f_hys the normal
// spring force without damping (magnitude: adhesive contacts resist rolling too), R the
// particle's radius. Two ways to integrate it (RollingModel, params.hpp):
//
// - elastic_plastic (Ai, Chen, Rotter & Ooi 2011, "Assessment of rolling
//   resistance models in discrete element simulations", model C; LIGGGHTS `epsd2`): a
//   torque spring M on the relative rolling rotation of the pair, dM = −k_r (ω_i − ω_j)_t dt
//   with k_r = k_t R*² (Iwashita & Oda 1998), kept in the tangent plane (the twisting part
//   is not rolling) and capped at eq. 5's limit; below the cap a dashpot of η_r times
//   2√(I_r k_r) damps the rotational oscillation. A particle at rest carries a steady torque
//   up to the cap, so the resistance is independent of time step and loading rate.
// - constant_torque (default; EDEM's constant directional torque, the paper's literal eq. 5):
//   −μr |f_hys| R ω̂, capped so that the pair of torques cannot reverse the relative rotation
//   within one step. Under a steady applied torque M the cap lets the particle creep at
//   ω = M dt / I: the bed's resistance then depends on the time step and the loading speed.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "rig/sim/contact/fused.hpp"
#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

// Per-contact rolling history (elastic_plastic): the spring torque on i, N·m (on j: −M).
struct RollingSpring {
  double mx = 0.0, my = 0.0, mz = 0.0;
};

namespace contact {

struct RollingTorques {
  double mrx = 0, mry = 0, mrz = 0;  // on i
  double mjx = 0, mjy = 0, mjz = 0;  // on j (zero for a surface)
};

struct RollingResistance {
  double mu_r = 0.0;
  bool elastic_plastic = false;
  double eta_r = 0.3;  // dashpot, fraction of critical

  static void check(const ContactParams& c, std::string_view where) {
    require_finite(c.rolling_friction, where, "rolling_friction");
    if (c.rolling_friction < 0.0) bad_param(where, "rolling_friction", num(c.rolling_friction) + " must be >= 0");
    require_finite(c.rolling_damping_ratio, where, "rolling_damping_ratio");
    if (c.rolling_damping_ratio < 0.0 || c.rolling_damping_ratio > 1.0)
      bad_param(where, "rolling_damping_ratio", num(c.rolling_damping_ratio) + " must be in [0, 1]");
  }
  RollingResistance() = default;
  RollingResistance(const ContactParams& c, std::string_view where)
      : mu_r(c.rolling_friction),
        elastic_plastic(c.rolling_model == RollingModel::elastic_plastic),
        eta_r(c.rolling_damping_ratio) {
    check(c, where);
  }

  // n: unit normal (j or surface towards i); wr: ω_i − ω_j; f_hys: normal spring force;
  // kt: tangential stiffness now; r_star: effective radius; ri, rj radii (rj <= 0: surface);
  // inv_ii, inv_ij inverse moments of inertia.
  [[gnu::always_inline]] void torque(RollingTorques& t, RollingSpring& s, double nx, double ny, double nz,
                                     double wrx, double wry, double wrz, double f_hys, double kt, double r_star,
                                     double ri, double rj, double inv_ii, double inv_ij, double dt) const {
    t.mrx = t.mry = t.mrz = t.mjx = t.mjy = t.mjz = 0.0;
    if (!(mu_r > 0.0)) return;
    if (elastic_plastic) spring(t, s, nx, ny, nz, wrx, wry, wrz, f_hys, kt, r_star, ri, rj, inv_ii, inv_ij, dt);
    else constant(t, wrx, wry, wrz, f_hys, ri, rj, inv_ii, inv_ij, dt);
  }

 private:
  [[gnu::always_inline]] void spring(RollingTorques& t, RollingSpring& s, double nx, double ny, double nz,
                                     double wrx, double wry, double wrz, double f_hys, double kt, double r_star,
                                     double ri, double rj, double inv_ii, double inv_ij, double dt) const {
    using fused::mul_add;
    const double wn = fused::dot3(wrx, wry, wrz, nx, ny, nz);
    const double wtx = mul_add(-wn, nx, wrx), wty = mul_add(-wn, ny, wry), wtz = mul_add(-wn, nz, wrz);
    {  // keep the spring in the current tangent plane (projection, as the shear spring)
      const double sn = fused::dot3(s.mx, s.my, s.mz, nx, ny, nz);
      s.mx = mul_add(-sn, nx, s.mx); s.my = mul_add(-sn, ny, s.my); s.mz = mul_add(-sn, nz, s.mz);
    }
    const double kr = kt * r_star * r_star;
    s.mx = mul_add(-kr * dt, wtx, s.mx); s.my = mul_add(-kr * dt, wty, s.my); s.mz = mul_add(-kr * dt, wtz, s.mz);
    const double limit = mu_r * std::abs(f_hys) * ri;
    const double m2 = fused::dot3(s.mx, s.my, s.mz, s.mx, s.my, s.mz);
    double mx = s.mx, my = s.my, mz = s.mz;
    if (m2 > limit * limit) {  // fully mobilised: eq. 5's torque, no dashpot
      const double k = limit / std::sqrt(m2);
      s.mx *= k; s.my *= k; s.mz *= k;
      mx = s.mx; my = s.my; mz = s.mz;
    } else if (eta_r > 0.0) {
      // I_r: the pair's reduced moment of inertia about the contact (rotations only).
      const double inv_sum = inv_ii + (rj > 0 ? inv_ij : 0.0);
      const double cr = inv_sum > 0.0 ? eta_r * 2.0 * std::sqrt(kr / inv_sum) : 0.0;
      mx = mul_add(-cr, wtx, mx); my = mul_add(-cr, wty, my); mz = mul_add(-cr, wtz, mz);
      const double d2 = fused::dot3(mx, my, mz, mx, my, mz);
      if (d2 > limit * limit) {  // the dashpot never takes the torque past the cap
        const double k = limit / std::sqrt(d2);
        mx *= k; my *= k; mz *= k;
      }
    }
    t.mrx = mx; t.mry = my; t.mrz = mz;
    if (rj > 0) { t.mjx = -mx; t.mjy = -my; t.mjz = -mz; }
  }

  [[gnu::always_inline]] void constant(RollingTorques& t, double wrx, double wry, double wrz, double f_hys,
                                       double ri, double rj, double inv_ii, double inv_ij, double dt) const {
    const double w2 = wrx * wrx + wry * wry + wrz * wrz;
    if (!(w2 > 0.0)) return;
    const double w = std::sqrt(w2);
    double unit = mu_r * std::abs(f_hys);
    const double rate = unit * dt * (ri * inv_ii + (rj > 0 ? rj * inv_ij : 0.0));
    if (rate > w) unit *= w / rate;
    const double ki = -unit * ri / w;
    t.mrx = ki * wrx; t.mry = ki * wry; t.mrz = ki * wrz;
    if (rj > 0) {
      const double kj = unit * rj / w;
      t.mjx = kj * wrx; t.mjy = kj * wry; t.mjz = kj * wrz;
    }
  }
};

}  // namespace contact
}  // namespace rig::sim
