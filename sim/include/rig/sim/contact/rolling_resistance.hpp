#pragma once
// Rolling resistance T_i = −μr |f_hys| R_i ω̂ (paper §2.4, eq. 5; EDEM's constant
// directional torque): ω̂ the direction of the relative rotation ω_i − ω_j, f_hys the normal
// spring force without damping (magnitude: adhesive contacts resist rolling too), R_i the
// particle's radius. Capped so that the pair of torques cannot reverse the relative
// rotation within one step (no chatter at rest).
#include <cmath>
#include <string_view>

#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim::contact {

struct RollingTorques {
  double mrx = 0, mry = 0, mrz = 0;  // on i
  double mjx = 0, mjy = 0, mjz = 0;  // on j (zero for a surface)
};

struct RollingResistance {
  double mu_r = 0.0;

  static void check(const ContactParams& c, std::string_view where) {
    require_finite(c.rolling_friction, where, "rolling_friction");
    if (c.rolling_friction < 0.0) bad_param(where, "rolling_friction", num(c.rolling_friction) + " must be >= 0");
  }
  RollingResistance() = default;
  RollingResistance(const ContactParams& c, std::string_view where) : mu_r(c.rolling_friction) { check(c, where); }

  // wr: ω_i − ω_j; ri, rj radii (rj <= 0: surface); inv_ii, inv_ij inverse moments of inertia.
  [[gnu::always_inline]] void torque(RollingTorques& t, double wrx, double wry, double wrz, double f_hys,
                                     double ri, double rj, double inv_ii, double inv_ij, double dt) const {
    t.mrx = t.mry = t.mrz = t.mjx = t.mjy = t.mjz = 0.0;
    if (!(mu_r > 0.0)) return;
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

}  // namespace rig::sim::contact
