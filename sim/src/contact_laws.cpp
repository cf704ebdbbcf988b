#include "rig/sim/contact_laws.hpp"

#include <cmath>
#include <mutex>
#include <vector>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rig::sim {

namespace {
[[noreturn]] void bad(std::string_view where, const char* key, const std::string& why) {
  throw std::invalid_argument(std::string(where) + "." + key + ": " + why);
}
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

void validate(const ContactParams& c, std::string_view where) {
  auto finite = [&](double v, const char* key) {
    if (!std::isfinite(v)) bad(where, key, "must be a finite number");
  };
  finite(c.restitution, "restitution");
  if (!(c.restitution > 0.0 && c.restitution <= 1.0))
    bad(where, "restitution", num(c.restitution) + " is outside (0, 1]");
  finite(c.friction, "friction");
  if (c.friction < 0.0) bad(where, "friction", num(c.friction) + " must be >= 0");
  finite(c.rolling_friction, "rolling_friction");
  if (c.rolling_friction < 0.0) bad(where, "rolling_friction", num(c.rolling_friction) + " must be >= 0");
  finite(c.surface_energy_j_m2, "surface_energy_j_m2");
  if (c.surface_energy_j_m2 < 0.0)
    bad(where, "surface_energy_j_m2", num(c.surface_energy_j_m2) + " J/m^2: surface energy must be >= 0");
  finite(c.pull_off_force_n, "pull_off_force_n");
  if (c.pull_off_force_n > 0.0)
    bad(where, "pull_off_force_n", num(c.pull_off_force_n) + " N: f0 is a pull-off (tensile) force, must be <= 0");
  finite(c.plasticity_ratio, "plasticity_ratio");
  if (!(c.plasticity_ratio >= 0.0 && c.plasticity_ratio < 1.0))
    bad(where, "plasticity_ratio", num(c.plasticity_ratio) + " is outside [0, 1) (k2 = k1/(1 - lambda_p))");
  finite(c.slope_exponent, "slope_exponent");
  if (!(c.slope_exponent > 0.0 && c.slope_exponent <= 5.0))
    bad(where, "slope_exponent", num(c.slope_exponent) + " is outside (0, 5]");
  finite(c.tensile_exponent, "tensile_exponent");
  if (!(c.tensile_exponent > 0.0 && c.tensile_exponent <= 20.0))
    bad(where, "tensile_exponent", num(c.tensile_exponent) + " is outside (0, 20]");
  finite(c.tangential_stiffness_multiplier, "tangential_stiffness_multiplier");
  if (c.tangential_stiffness_multiplier < 0.0)
    bad(where, "tangential_stiffness_multiplier", num(c.tangential_stiffness_multiplier) + " must be >= 0");
  if (c.model == NormalModel::hertz_mindlin && (c.surface_energy_j_m2 != 0.0 || c.pull_off_force_n != 0.0))
    bad(where, "model", "hertz_mindlin has no adhesion: set surface_energy_j_m2 and pull_off_force_n to 0");
}

ContactLaw make_law(const ContactParams& c, std::string_view where) {
  validate(c, where);
  ContactLaw L;
  L.model = c.model;
  L.n = c.model == NormalModel::eepa ? c.slope_exponent : 1.5;
  L.x = c.tensile_exponent;
  L.lambda_p = c.model == NormalModel::eepa ? c.plasticity_ratio : 0.0;
  L.lambda_p_root = std::pow(L.lambda_p, 1.0 / L.n);
  L.k2_over_k1 = 1.0 / (1.0 - L.lambda_p);
  L.f0_n = c.model == NormalModel::eepa ? c.pull_off_force_n : 0.0;
  L.surface_energy = c.model == NormalModel::eepa ? c.surface_energy_j_m2 : 0.0;
  L.kt_multiplier = c.tangential_stiffness_multiplier;
  L.friction = c.friction;
  L.rolling_friction = c.rolling_friction;
  L.n_is_three_halves = L.n == 1.5;
  L.x_is_five = L.x == 5.0;
  const double le = std::log(c.restitution);
  L.tangential_beta = c.restitution >= 1.0 ? 0.0 : -le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
  try {
    L.damping_gamma = damping_gamma(c);
  } catch (const std::invalid_argument& e) {
    bad(where, "restitution", e.what());
  }
  return L;
}

double free_collision_restitution(const ContactParams& c, double gamma, bool elastic_hertz) {
  // Dimensionless: u'' = −f(u) − γ u^((n−1)/2) u', u(0) = 0, u'(0) = 1, k1 = m = 1.
  // Velocity Verlet with the half-step velocity in the damping term, as the simulation.
  ContactParams q = c;
  q.surface_energy_j_m2 = 0.0;
  q.pull_off_force_n = 0.0;
  if (elastic_hertz) { q.model = NormalModel::hertz_mindlin; }
  ContactLaw L;
  L.model = q.model;
  L.n = q.model == NormalModel::eepa ? q.slope_exponent : 1.5;
  L.x = q.tensile_exponent;
  L.lambda_p = q.model == NormalModel::eepa ? q.plasticity_ratio : 0.0;
  L.lambda_p_root = std::pow(L.lambda_p, 1.0 / L.n);
  L.k2_over_k1 = 1.0 / (1.0 - L.lambda_p);
  L.n_is_three_halves = L.n == 1.5;
  L.x_is_five = L.x == 5.0;
  const double p = 0.5 * (L.n - 1.0);
  EepaState st;
  auto force = [&](double u, double v) {
    if (u <= 0.0) return 0.0;
    const double spring = L.model == NormalModel::eepa ? eepa_spring(L, 1.0, 1.0, 1.0, u, st).force_n
                                                        : u * std::sqrt(u);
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
double damping_gamma_uncached(const ContactParams& c);
}

// γ depends only on (model, damping mode, e, n, λp): cached, as every Simulation builds
// three laws and a bed builds several Simulations.
double damping_gamma(const ContactParams& c) {
  struct Key {
    int model, mode;
    double e, n, lp;
    bool operator==(const Key&) const = default;
  };
  static std::mutex mu;
  static std::vector<std::pair<Key, double>> cache;
  const Key k{static_cast<int>(c.model), static_cast<int>(c.damping), c.restitution,
              c.model == NormalModel::eepa ? c.slope_exponent : 1.5,
              c.model == NormalModel::eepa ? c.plasticity_ratio : 0.0};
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

double effective_youngs_pa(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson * a.poisson) / a.youngs_modulus_pa() +
                (1.0 - b.poisson * b.poisson) / b.youngs_modulus_pa());
}
double effective_shear_pa(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson) / a.shear_modulus_pa + (2.0 - b.poisson) / b.shear_modulus_pa);
}

}  // namespace rig::sim
