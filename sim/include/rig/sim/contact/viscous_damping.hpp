#pragma once
// Viscous normal damping c_n = γ √(m* k1) δ^((n−1)/2), γ solved for the restitution
// coefficient e (paper Table 6/7): the contact ODE m δ'' = −f(δ) − γ √(m k1) δ^((n−1)/2) δ'
// is scale-free, so γ depends on e, n and λp only and is found once by bisection on the
// integrated free head-on collision (DampingMode, params.hpp); LIGGGHTS's
// √(4 m* k1/(1+(π/ln e)²)) is not used.
#include <string_view>

#include "rig/sim/contact/fused.hpp"
#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

// γ such that a free head-on collision with the adhesion-free law of `c` (f0 = 0, Δγ = 0)
// rebounds with restitution c.restitution (DampingMode::total), or such that the elastic
// Hertz law would (DampingMode::viscous_only). Throws std::invalid_argument for an e the
// plastic hysteresis alone already undercuts. Cached per (model, mode, e, n, λp).
double damping_gamma(const ContactParams& c);
// Restitution of that free collision for a given γ (integrated numerically).
double free_collision_restitution(const ContactParams& c, double gamma, bool elastic_hertz);

namespace contact {

struct ViscousDamping {
  double gamma = 0.0;

  static void check(const ContactParams& c, std::string_view where) {
    require_finite(c.restitution, where, "restitution");
    if (!(c.restitution > 0.0 && c.restitution <= 1.0))
      bad_param(where, "restitution", num(c.restitution) + " is outside (0, 1]");
  }
  ViscousDamping() = default;
  ViscousDamping(const ContactParams& c, std::string_view where) {
    check(c, where);
    try {
      gamma = damping_gamma(c);
    } catch (const std::invalid_argument& e) {
      bad_param(where, "restitution", e.what());
    }
  }
  // The damped normal force f_hys − c_n v_n (v_n > 0 separating); dpow = δ^((n−1)/2).
  [[gnu::always_inline]] double normal_force(double f_hys, double sqrt_mk1, double dpow, double vn) const {
    const double cn = gamma * sqrt_mk1 * dpow;
    return fused::mul_add(-cn, vn, f_hys);
  }
};

}  // namespace contact
}  // namespace rig::sim
