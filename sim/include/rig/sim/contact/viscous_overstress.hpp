#pragma once
// Viscous overstress on the EEPA spring: the rate effect of wet soil in the twin.
//
// A wet soil aggregate compressed faster than its pore water can drain away carries an
// excess pore pressure on top of the skeleton's resistance; held, the excess dissipates as
// the water drains (consolidation; the paper's §2.3 reads its tests as "partially drained").
// On a contact this is a Maxwell arm — a spring κ k1 in series with a dashpot of relaxation
// time τ, on the normal law's variable x = δ^n — in parallel with the EEPA spring:
//
//     df_os/dt = κ k1 dx/dt − f_os / τ,    f_os >= 0
//
// Loading far faster than τ meets k1 + κ k1; far slower, k1 (the rate-independent EEPA of
// the paper's §2.4). Unloading takes the arm's force back down at κ k1 (a Maxwell arm is
// passive: it never returns more work than it took); the overstress is compressive only
// (f_os is held at 0 instead of going tensile: suction is the adhesion's part, Δγ and f0).
// The arm adds to the spring force f_hys, so the Coulomb and rolling limits see it.
// At the 5 mm/min extraction it carries κ k1 ẋ τ, small for τ of seconds, and the
// penetration's overstress has drained by the adhesion peak: adhesion stays nearly
// rate-independent, as the paper measured (Discussion: < 5 % between 50 and 500 mm/min).
//
// Integrated exactly for a constant rate over the step (exponential integrator, stable for
// any τ/dt): f ← max(0, a f + κ b k1 Δx), a = e^(−dt/τ), b = (τ/dt)(1 − a).
#include <cmath>
#include <string_view>

#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim::contact {

struct ViscousOverstress {
  double ratio = 0.0;         // κ: the arm's stiffness / k1 (0 = off, the rate-independent law)
  double relaxation_s = 1.0;  // τ, s
  double decay = 1.0;         // a = e^(−dt/τ)
  double gain = 0.0;          // κ b = κ (τ/dt)(1 − a): arm force per unit k1 Δx

  static void check(const ContactParams& c, std::string_view where) {
    require_finite(c.overstress_ratio, where, "overstress_ratio");
    if (!(c.overstress_ratio >= 0.0 && c.overstress_ratio <= 50.0))
      bad_param(where, "overstress_ratio", num(c.overstress_ratio) + " is outside [0, 50] (0 = rate-independent)");
    require_finite(c.overstress_relaxation_s, where, "overstress_relaxation_s");
    if (!(c.overstress_relaxation_s > 0.0 && c.overstress_relaxation_s <= 1000.0))
      bad_param(where, "overstress_relaxation_s", num(c.overstress_relaxation_s) + " s is outside (0, 1000] s");
    if (c.overstress_ratio > 0.0 && c.model != NormalModel::eepa)
      bad_param(where, "overstress_ratio", "acts on the EEPA spring's x = delta^n: it needs model = eepa");
  }
  ViscousOverstress() = default;
  // dt_s: the simulation's time step (the integrator's constants depend on it); <= 0 only
  // with the arm off.
  ViscousOverstress(const ContactParams& c, std::string_view where, double dt_s) {
    check(c, where);
    ratio = c.overstress_ratio;
    relaxation_s = c.overstress_relaxation_s;
    if (ratio == 0.0) return;
    if (!(dt_s > 0.0)) bad_param(where, "overstress_ratio", "needs the simulation's time step (> 0)");
    const double r = dt_s / relaxation_s;
    decay = std::exp(-r);
    gain = ratio * -std::expm1(-r) / r;
  }
  bool active() const { return ratio > 0.0; }

  // Advances the arm's force `f_os` (N) by one step in which x = δ^n changed by dx; returns
  // the new force.
  [[gnu::always_inline]] double advance(double& f_os, double k1, double dx) const {
    const double f = decay * f_os + gain * k1 * dx;
    f_os = f > 0.0 ? f : 0.0;
    return f_os;
  }

  // The stiffest slope a contact meets, as a multiple of the unloading line's k2 = k1/(1 − λp)
  // that the Rayleigh time step already resolves: (k2 + κ k1)/k2 = 1 + κ (1 − λp).
  static double stiffness_factor(const ContactParams& c) {
    return 1.0 + c.overstress_ratio * (1.0 - c.plasticity_ratio);
  }
};

}  // namespace rig::sim::contact
