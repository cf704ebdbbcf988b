#pragma once
// Hertz normal spring f = k1 δ^(3/2), k1 = (4/3) E* √R*, with the Mindlin no-slip
// tangential stiffness k_t = 8 G* √(R* δ); no adhesion, no normal history. The elastic
// reference law (cross-checks against closed forms: tests/sim/contact_physics_test.cpp).
#include <cmath>

#include "rig/sim/contact/normal_force.hpp"
#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim::contact {

struct HertzNormal {
  static constexpr bool three_halves = true;  // n = 3/2: δ^((n−1)/2) = δ^(1/4)

  static void check(const ContactParams& c, std::string_view where) {
    if (c.surface_energy_j_m2 != 0.0 || c.pull_off_force_n != 0.0)
      bad_param(where, "model", "hertz_mindlin has no adhesion: set surface_energy_j_m2 and pull_off_force_n to 0");
  }
  HertzNormal() = default;
  HertzNormal(const ContactParams& c, std::string_view where) { check(c, where); }

  // No history: the EEPA state the contact carries is left untouched.
  template <class State> void start(State&) const {}
  template <class State>
  [[gnu::always_inline]] NormalForce force(double k1, double, double, double delta, double sqrt_d, State&) const {
    return {k1 * delta * sqrt_d, 0.0, 0.0};
  }
  // No overlap history: the viscous overstress is refused with this law.
  [[gnu::always_inline]] double power_change(double, double) const { return 0.0; }
  // δ^((n−1)/2) (normal and tangential damping) and δ^(n−1) (tangential stiffness).
  [[gnu::always_inline]] double damping_power(double, double sqrt_d) const { return std::sqrt(sqrt_d); }
  [[gnu::always_inline]] double tangent_power(double, double sqrt_d) const { return sqrt_d; }
  [[gnu::always_inline]] double tangent_damping_power(double dpow, double, double) const { return dpow; }
  // Mindlin: k_t / √δ = 8 G* √R*.
  [[gnu::always_inline]] double tangential_stiffness0(double, double g_star, double sqrt_r) const {
    return 8.0 * g_star * sqrt_r;
  }
};

// Hertz loading stiffness k1 = (4/3) E* √R* (N/m^1.5; also EEPA's k1 for n = 1.5).
inline double hertz_k1(double e_star_pa, double r_star_m) {
  return 4.0 / 3.0 * e_star_pa * std::sqrt(r_star_m);
}

}  // namespace rig::sim::contact
