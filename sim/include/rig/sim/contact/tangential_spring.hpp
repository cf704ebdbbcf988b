#pragma once
// Tangential spring on the shear displacement with EDEM-style damping and the Coulomb limit
// μ (f_hys + |f_min|) (paper §2.4, eq. 4). The stiffness k_t comes from the normal law
// (EEPA: multiplier × tangent of the loading curve; Mindlin: 8 G* √(R* δ)).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include "rig/sim/contact/fused.hpp"
#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

// Per-contact tangential history: the shear displacement, kept in the tangent plane, m.
struct ShearDisplacement {
  double sx = 0.0, sy = 0.0, sz = 0.0;
};

namespace contact {

struct TangentialForce {
  double x, y, z;
};

struct TangentialSpring {
  double friction = 0.5;  // μ
  double beta = 0.0;      // damping ratio from e: −ln e / √(ln² e + π²)

  static void check(const ContactParams& c, std::string_view where) {
    require_finite(c.friction, where, "friction");
    if (c.friction < 0.0) bad_param(where, "friction", num(c.friction) + " must be >= 0");
  }
  TangentialSpring() = default;
  TangentialSpring(const ContactParams& c, std::string_view where) : friction(c.friction) {
    check(c, where);
    const double le = std::log(c.restitution);
    beta = c.restitution >= 1.0 ? 0.0 : -le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
  }

  // n: unit normal; vr: relative contact-point velocity, vn = vr·n; kt: stiffness now,
  // sqrt_mkt0 = √(m* kt0), ct_scale = √(kt/kt0); f_hys + pull_off: the normal spring force
  // measured from the most tensile force the contact can carry (never negative in the limit).
  [[gnu::always_inline]] TangentialForce force(ShearDisplacement& s, double nx, double ny, double nz, double vrx,
                                               double vry, double vrz, double vn, double dt, double kt,
                                               double sqrt_mkt0, double ct_scale, double f_hys,
                                               double pull_off) const {
    using fused::mul_add;
    const double vtx = mul_add(-vn, nx, vrx), vty = mul_add(-vn, ny, vry), vtz = mul_add(-vn, nz, vrz);
    {  // rotate the spring into the current tangent plane (projection; second-order loss)
      const double sn = fused::dot3(s.sx, s.sy, s.sz, nx, ny, nz);
      s.sx = mul_add(-sn, nx, s.sx); s.sy = mul_add(-sn, ny, s.sy); s.sz = mul_add(-sn, nz, s.sz);
    }
    s.sx = mul_add(vtx, dt, s.sx); s.sy = mul_add(vty, dt, s.sy); s.sz = mul_add(vtz, dt, s.sz);
    // EDEM-style tangential damping c_t = 2√(5/6) β √(m* k_t).
    const double ct = 2.0 * 0.9128709291752769 * beta * sqrt_mkt0 * ct_scale;
    double ftx = mul_add(-kt, s.sx, -(ct * vtx)), fty = mul_add(-kt, s.sy, -(ct * vty)),
           ftz = mul_add(-kt, s.sz, -(ct * vtz));
    // Coulomb limit μ (F_n + adhesion): zero exactly at pull-off (like JKR's μ(F + 2F_c)).
    const double limit = friction * std::max(0.0, f_hys + pull_off);
    const double ft2 = fused::dot3(ftx, fty, ftz, ftx, fty, ftz);
    if (ft2 > limit * limit) {
      const double k = ft2 > 0.0 ? limit / std::sqrt(ft2) : 0.0;
      ftx *= k; fty *= k; ftz *= k;
      if (kt > 0.0) { s.sx = -ftx / kt; s.sy = -fty / kt; s.sz = -ftz / kt; }
    }
    return {ftx, fty, ftz};
  }
};

}  // namespace contact
}  // namespace rig::sim
