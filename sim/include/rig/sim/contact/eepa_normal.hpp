#pragma once
// The Edinburgh Elasto-Plastic Adhesion normal law (Thakur et al. 2014; LIGGGHTS model
// "edinburgh"; paper §2.4, eqs. 1–3, Table 5). Compression positive, δ = overlap (m),
// f0 <= 0:
//   loading    f = f0 + k1 δ^n                 while λp^(1/n) δ is a new maximum of δp
//   unloading  f = f0 + k2 (δ^n − δp^n)        k2 = k1 / (1 − λp)
//   adhesive   f = f0 − k_adh δ^X              below δ_min, the unloading line's meeting
//                                              point with the adhesion limit
// δp, the plastic overlap, is the running maximum of λp^(1/n) δ; k_adh follows from Δγ
// through δ_min (sim/README.md has the branch rules and the choices made).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "rig/sim/contact/fused.hpp"
#include "rig/sim/contact/normal_force.hpp"
#include "rig/sim/contact/param_error.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

enum class EepaBranch : std::uint8_t { loading = 0, unloading = 1, adhesive = 2 };

// Per-contact normal history (EEPA).
struct EepaState {
  double delta_p = 0.0;      // plastic overlap δp, m
  double delta_prev = 0.0;   // overlap at the previous evaluation, m (detects reloading)
  EepaBranch branch = EepaBranch::loading;
  // Cache of quantities that change only with δp (not part of the model's state).
  double cached_dp = -1.0;   // δp the cache belongs to
  double cached_dp_n = 0.0;  // δp^n
  double cached_fa = 0.0;    // (3/2)πΔγ a(δp)
  double cached_kadh = 0.0;  // k_adh(δp) (< 0: no adhesive branch)
};

// Contact radius at overlap δ: the circle where the undeformed bodies intersect (a modelling
// choice, sim/README.md "wall contact radius"). Sphere–sphere (radii ri, rj):
// a² = ri² − ((d² + ri² − rj²)/(2d))², d = ri+rj−δ, i.e. a² = R δ − δ²/4 for equal spheres;
// sphere–wall (rj <= 0): a² = 2 ri δ − δ².
inline double contact_radius_m(double ri, double rj, double delta) {
  if (delta <= 0.0) return 0.0;
  double a2;
  if (rj <= 0.0) {
    a2 = 2.0 * ri * delta - delta * delta;
  } else if (ri == rj) {
    a2 = ri * delta - 0.25 * delta * delta;
  } else {
    const double d = ri + rj - delta;
    const double xx = (d * d + ri * ri - rj * rj) / (2.0 * d);
    a2 = ri * ri - xx * xx;
  }
  return a2 > 0.0 ? std::sqrt(a2) : 0.0;
}

namespace contact {

struct EepaNormal {
  double n = 1.5, x = 5.0;
  double lambda_p = 0.75;
  double lambda_p_root = 0.0;   // λp^(1/n): δp = running max of λp^(1/n) δ
  double k2_over_k1 = 4.0;      // 1 / (1 − λp)
  double f0_n = 0.0;            // constant pull-off force (<= 0)
  double surface_energy = 0.0;  // Δγ, J/m²
  double kt_multiplier = 2.0 / 7.0;  // tangential stiffness / tangent of the loading curve
  bool n_is_three_halves = true;
  bool x_is_five = true;

  // Ranges of the EEPA coefficients (checked for every family, whichever its model).
  static void check(const ContactParams& c, std::string_view where);
  EepaNormal() { derive(); }
  EepaNormal(const ContactParams& c, std::string_view where) {
    check(c, where);
    n = c.slope_exponent;
    x = c.tensile_exponent;
    lambda_p = c.plasticity_ratio;
    f0_n = c.pull_off_force_n;
    surface_energy = c.surface_energy_j_m2;
    kt_multiplier = c.tangential_stiffness_multiplier;
    derive();
  }

  // δ^n and δ^X with the n = 1.5, X = 5 fast paths.
  double pow_n(double d) const { return n_is_three_halves ? d * std::sqrt(d) : std::pow(d, n); }
  double pow_x(double d) const {
    if (x_is_five) { const double d2 = d * d; return d2 * d2 * d; }
    return std::pow(d, x);
  }

  void start(EepaState& st) const { st = EepaState{}; }
  // The hysteretic spring at overlap `delta` > 0; updates `st`. ri, rj: radii for the
  // contact radius (rj <= 0: wall). k1: loading stiffness. sqrt_d (unused) keeps the
  // signature of the other normal laws.
  [[gnu::always_inline]] NormalForce force(double k1, double ri, double rj, double delta, double /*sqrt_d*/,
                                           EepaState& st) const;

  // How much x = δ^n changed since the previous evaluation at δ_prev (the viscous
  // overstress's drive; EepaState::delta_prev before force() updates it).
  [[gnu::always_inline]] double power_change(double delta, double delta_prev) const {
    return pow_n(delta) - pow_n(delta_prev);
  }

  // δ^((n−1)/2) (normal and tangential damping) and δ^(n−1) (tangential stiffness).
  [[gnu::always_inline]] double damping_power(double delta, double sqrt_d) const {
    return n_is_three_halves ? std::sqrt(sqrt_d) : std::pow(delta, 0.5 * (n - 1.0));
  }
  [[gnu::always_inline]] double tangent_power(double delta, double sqrt_d) const {
    return n_is_three_halves ? sqrt_d : std::pow(delta, n - 1.0);
  }
  // √(k_t / k_t0) = δ^((n−1)/2) for the tangential damping (dpow: damping_power()).
  [[gnu::always_inline]] double tangent_damping_power(double dpow, double kt, double kt0) const {
    return n_is_three_halves ? dpow : std::sqrt(kt / kt0);
  }
  // k_t = multiplier × tangent of the loading curve, n k1 δ^(n−1) (Thakur et al. 2014 use
  // k_t = multiplier × k1 for n = 1, which this reduces to); this is k_t / δ^(n−1).
  [[gnu::always_inline]] double tangential_stiffness0(double k1, double, double) const {
    return kt_multiplier * n * k1;
  }

 private:
  void derive() {
    lambda_p_root = std::pow(lambda_p, 1.0 / n);
    k2_over_k1 = 1.0 / (1.0 - lambda_p);
    n_is_three_halves = n == 1.5;
    x_is_five = x == 5.0;
  }
};

inline void EepaNormal::check(const ContactParams& c, std::string_view where) {
  require_finite(c.surface_energy_j_m2, where, "surface_energy_j_m2");
  if (c.surface_energy_j_m2 < 0.0)
    bad_param(where, "surface_energy_j_m2", num(c.surface_energy_j_m2) + " J/m^2: surface energy must be >= 0");
  require_finite(c.pull_off_force_n, where, "pull_off_force_n");
  if (c.pull_off_force_n > 0.0)
    bad_param(where, "pull_off_force_n", num(c.pull_off_force_n) + " N: f0 is a pull-off (tensile) force, must be <= 0");
  require_finite(c.plasticity_ratio, where, "plasticity_ratio");
  if (!(c.plasticity_ratio >= 0.0 && c.plasticity_ratio < 1.0))
    bad_param(where, "plasticity_ratio", num(c.plasticity_ratio) + " is outside [0, 1) (k2 = k1/(1 - lambda_p))");
  require_finite(c.slope_exponent, where, "slope_exponent");
  if (!(c.slope_exponent > 0.0 && c.slope_exponent <= 5.0))
    bad_param(where, "slope_exponent", num(c.slope_exponent) + " is outside (0, 5]");
  require_finite(c.tensile_exponent, where, "tensile_exponent");
  if (!(c.tensile_exponent > 0.0 && c.tensile_exponent <= 20.0))
    bad_param(where, "tensile_exponent", num(c.tensile_exponent) + " is outside (0, 20]");
  require_finite(c.tangential_stiffness_multiplier, where, "tangential_stiffness_multiplier");
  if (c.tangential_stiffness_multiplier < 0.0)
    bad_param(where, "tangential_stiffness_multiplier", num(c.tangential_stiffness_multiplier) + " must be >= 0");
}

// ~70 lines: the branch rules of one law read best in one place (and the inner loop's
// floating-point operation order is pinned by tests/sim/golden_test.cpp).
[[gnu::always_inline]] inline NormalForce EepaNormal::force(double k1, double ri, double rj, double delta, double,
                                                            EepaState& st) const {
  constexpr double kPi = 3.14159265358979323846;
  const double k2 = k2_over_k1 * k1;
  const double dn = pow_n(delta);
  // (3/2)πΔγa at δp (a = contact radius at δp), δp^n and k_adh: they change only with δp,
  // so they are cached in the state.
  // k_adh = (3/2)πΔγa / δ_min^X with δ_min^n = δp^n − (3/2)πΔγa/k2 (Thakur et al. 2014). It
  // is < 0 when there is no adhesive branch: δ_min^n <= 0, i.e. the unloading line reaches
  // the adhesion limit only past separation, so it is followed down to δ = 0. With Δγ = 0,
  // k_adh = 0: the adhesive branch is the constant f0 below δp.
  auto refresh = [&]() {
    if (st.cached_dp == st.delta_p) return;
    st.cached_dp = st.delta_p;
    st.cached_dp_n = pow_n(st.delta_p);
    st.cached_fa = surface_energy > 0.0 ? 1.5 * kPi * surface_energy * contact_radius_m(ri, rj, st.delta_p) : 0.0;
    st.cached_kadh = std::numeric_limits<double>::quiet_NaN();  // computed when needed
  };
  auto kadh = [&]() {
    if (st.cached_kadh != st.cached_kadh) {
      const double dmin_n = st.cached_dp_n - st.cached_fa / k2;
      st.cached_kadh = dmin_n <= 0.0 ? -1.0
                       : st.cached_fa > 0.0
                           ? st.cached_fa / pow_x(n_is_three_halves ? std::cbrt(dmin_n * dmin_n)
                                                                    : std::pow(dmin_n, 1.0 / n))
                           : 0.0;
    }
    return st.cached_kadh;
  };
  // Reloading from the adhesive branch: reset δp so that the k2 line passes through the
  // current point, δp^n = δ^n + (k_adh/k2) δ^X (k_adh of the δp before the reset). While
  // the overlap grows the contact then stays on that k2 line (or joins the loading curve):
  // the adhesive branch is an unloading path only (otherwise −k_adh δ^X, which grows more
  // tensile with δ, would pull the contact in without bound).
  // Only while δ is still on the adhesive branch (δ <= δ_min, where k_adh δ^X <= (3/2)πΔγa,
  // so δp can only fall): a step that carries δ past δ_min has left the branch for the
  // unloading line of the old δp, and k_adh δ^X there would raise δp, and the tension, by
  // (δ/δ_min)^X without bound (tests/sim/eepa_test.cpp, "ReloadingPastDeltaMin...").
  const bool reloading = delta > st.delta_prev;
  if (st.branch == EepaBranch::adhesive && reloading) {
    refresh();
    const double ka = kadh();
    if (ka >= 0.0) st.delta_p = std::min(st.delta_p, std::pow(dn + ka / k2 * pow_x(delta), 1.0 / n));
  }
  // Loading while λp^(1/n) δ is a new maximum of the plastic overlap (there the k1 curve
  // lies below the k2 line through δp).
  const bool loading = lambda_p_root * delta >= st.delta_p;
  if (loading) st.delta_p = lambda_p_root * delta;
  st.delta_prev = delta;
  NormalForce out;
  refresh();
  out.pull_off_n = -f0_n + st.cached_fa;
  if (loading) {
    st.branch = EepaBranch::loading;
    out.force_n = fused::mul_add(k1, dn, f0_n);
    return out;
  }
  const double f_unload = k2 * (dn - st.cached_dp_n);
  if (f_unload < 0.0 && !reloading) {
    const double ka = kadh();
    if (ka >= 0.0) {
      const double f_adh = -ka * pow_x(delta);
      if (f_unload < f_adh) {
        st.branch = EepaBranch::adhesive;
        out.force_n = f0_n + f_adh;
        out.k_adh = ka;
        return out;
      }
    }
  }
  st.branch = EepaBranch::unloading;
  out.force_n = f0_n + f_unload;
  return out;
}

}  // namespace contact
}  // namespace rig::sim
