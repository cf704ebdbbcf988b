// Solving the normal damping factor γ for a restitution coefficient (viscous_damping.hpp).
#include "rig/sim/contact/viscous_damping.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/sim/contact/eepa_normal.hpp"

namespace rig::sim {

using contact::num;

double free_collision_restitution(const ContactParams& c, double gamma, bool elastic_hertz) {
  // Dimensionless: u'' = −f(u) − γ u^((n−1)/2) u', u(0) = 0, u'(0) = 1, k1 = m = 1.
  // Velocity Verlet with the half-step velocity in the damping term, as the simulation.
  // A viscous overstress arm (contact/viscous_overstress.hpp) is part of the complete law: a
  // collision lasts about a millisecond, far shorter than its relaxation time, so the arm
  // acts as the elastic spring κ u^n beside the EEPA spring (which makes the contact less
  // plastic: γ is solved with it, so the collision still rebounds at e).
  ContactParams q = c;
  q.surface_energy_j_m2 = 0.0;
  q.pull_off_force_n = 0.0;
  if (elastic_hertz) { q.model = NormalModel::hertz_mindlin; }
  const bool eepa = q.model == NormalModel::eepa;
  contact::EepaNormal L;
  if (eepa) L = contact::EepaNormal(q, "damping");
  const double n = eepa ? L.n : 1.5;
  const double p = 0.5 * (n - 1.0);
  const double arm = eepa ? q.overstress_ratio : 0.0;
  EepaState st;
  auto force = [&](double u, double v) {
    if (u <= 0.0) return 0.0;
    const double spring = eepa ? L.force(1.0, 1.0, 1.0, u, 0.0, st).force_n + arm * L.pow_n(u) : u * std::sqrt(u);
    const double up = p == 0.25 ? std::sqrt(std::sqrt(u)) : std::pow(u, p);
    return spring + gamma * up * v;  // v = du/dt, force resists approach
  };
  const double h = 2e-4;
  double u = 0.0, v = 1.0, f = 0.0;
  for (int k = 0; k < 2000000; ++k) {
    v -= 0.5 * h * f;
    u += h * v;
    f = force(u, v);
    v -= 0.5 * h * f;
    if (u <= 0.0 && k > 0) return std::max(0.0, -v);
  }
  return 0.0;  // never came out (overdamped): e = 0
}

namespace {
double damping_gamma_uncached(const ContactParams& c) {
  const bool elastic = c.damping == DampingMode::viscous_only || c.model == NormalModel::hertz_mindlin;
  const double e = c.restitution;
  const double e0 = free_collision_restitution(c, 0.0, elastic);
  if (e >= e0 - 1e-6) {
    if (e > e0 + 0.005)
      throw std::invalid_argument("restitution " + num(e) + " is above " + num(e0) +
                                  ", what the plastic hysteresis alone gives (lambda_p): lower "
                                  "plasticity_ratio or use damping = \"viscous_only\"");
    return 0.0;
  }
  double lo = 0.0, hi = 1.0;
  while (free_collision_restitution(c, hi, elastic) > e && hi < 1e4) hi *= 2.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (free_collision_restitution(c, mid, elastic) > e) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

// γ depends only on (model, damping mode, e, n, λp, κ): cached, as every Simulation builds
// three laws and a bed builds several Simulations.
double damping_gamma(const ContactParams& c) {
  struct Key {
    int model, mode;
    double e, n, lp, kappa;
    bool operator==(const Key&) const = default;
  };
  static std::mutex mu;
  static std::vector<std::pair<Key, double>> cache;
  const Key k{static_cast<int>(c.model), static_cast<int>(c.damping), c.restitution,
              c.model == NormalModel::eepa ? c.slope_exponent : 1.5,
              c.model == NormalModel::eepa ? c.plasticity_ratio : 0.0,
              c.model == NormalModel::eepa && c.damping == DampingMode::total ? c.overstress_ratio : 0.0};
  {
    std::lock_guard lock(mu);
    for (const auto& [key, g] : cache)
      if (key == k) return g;
  }
  const double g = damping_gamma_uncached(c);  // throws for unreachable e (not cached)
  std::lock_guard lock(mu);
  if (cache.size() > 256) cache.clear();
  cache.emplace_back(k, g);
  return g;
}

}  // namespace rig::sim
