#pragma once
// Contact laws as small pure pieces (DESIGN.md "The DEM twin"; paper eqs. 1–5). Compression
// positive, δ = overlap (m), f0 <= 0. The simulation calls these from its inner loop, so
// they are inline and free of virtual calls; parameters are validated once when a
// ContactLaw is built (make_law).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

// A contact family's law with everything derived that the inner loop needs.
struct ContactLaw {
  NormalModel model = NormalModel::eepa;
  double n = 1.5, x = 5.0;
  double lambda_p = 0.75;
  double lambda_p_root = 0.0;   // λp^(1/n): δp = running max of λp^(1/n) δ
  double k2_over_k1 = 4.0;      // 1 / (1 − λp)
  double f0_n = 0.0;            // constant pull-off force (<= 0)
  double surface_energy = 0.0;  // Δγ, J/m²
  double kt_multiplier = 2.0 / 7.0;
  double friction = 0.5, rolling_friction = 0.0;
  double damping_gamma = 0.0;   // c_n = γ √(m* k1) δ^((n−1)/2), γ solved from e (damping.cpp)
  double tangential_beta = 0.0; // EDEM-style tangential damping: c_t = 2√(5/6) β √(m* k_t)
  bool n_is_three_halves = true;
  bool x_is_five = true;
};

// Validates `c` (throws std::invalid_argument naming `where`.key) and derives the law.
ContactLaw make_law(const ContactParams& c, std::string_view where);

// δ^n with the n = 1.5 fast path.
inline double pow_n(const ContactLaw& L, double d) {
  return L.n_is_three_halves ? d * std::sqrt(d) : std::pow(d, L.n);
}
inline double pow_x(const ContactLaw& L, double d) {
  if (L.x_is_five) { const double d2 = d * d; return d2 * d2 * d; }
  return std::pow(d, L.x);
}

// Contact radius at overlap δp: the circle where the undeformed bodies intersect
// (DESIGN.md). Sphere–sphere (radii ri, rj): a² = ri² − ((d² + ri² − rj²)/(2d))², d = ri+rj−δ,
// i.e. a² = R δ − δ²/4 for equal spheres; sphere–wall (rj <= 0): a² = 2 ri δ − δ².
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

// Hertz loading stiffness k1 = (4/3) E* √R* (DESIGN.md; N/m^1.5 for n = 1.5).
inline double hertz_k1(double e_star_pa, double r_star_m) {
  return 4.0 / 3.0 * e_star_pa * std::sqrt(r_star_m);
}

// Result of the EEPA spring at one step.
struct EepaForce {
  double force_n = 0.0;        // f_hys, compression positive (f0 included)
  double pull_off_n = 0.0;     // |f_min| = |f0| + (3/2)πΔγa: the most tensile force the
                               // contact can carry now; the Coulomb limit is μ(f_hys + |f_min|)
  double k_adh = 0.0;          // adhesive stiffness used, N/m^X
};

// The EEPA hysteretic spring (DESIGN.md). `delta` > 0; updates `st`.
// ri, rj: radii for the contact radius (rj <= 0: wall). k1: loading stiffness.
[[gnu::always_inline]] inline EepaForce eepa_spring(const ContactLaw& L, double k1, double ri, double rj, double delta,
                             EepaState& st) {
  constexpr double kPi = 3.14159265358979323846;
  const double k2 = L.k2_over_k1 * k1;
  const double dn = pow_n(L, delta);
  // (3/2)πΔγa at δp (a = contact radius at δp), δp^n and k_adh: they change only with δp,
  // so they are cached in the state.
  // k_adh = (3/2)πΔγa / δ_min^X with δ_min^n = δp^n − (3/2)πΔγa/k2 (DESIGN.md). It is < 0
  // when there is no adhesive branch: δ_min^n <= 0, i.e. the unloading line reaches the
  // adhesion limit only past separation, so it is followed down to δ = 0. With Δγ = 0,
  // k_adh = 0: the adhesive branch is the constant f0 below δp.
  auto refresh = [&]() {
    if (st.cached_dp == st.delta_p) return;
    st.cached_dp = st.delta_p;
    st.cached_dp_n = pow_n(L, st.delta_p);
    st.cached_fa = L.surface_energy > 0.0
                       ? 1.5 * kPi * L.surface_energy * contact_radius_m(ri, rj, st.delta_p)
                       : 0.0;
    st.cached_kadh = std::numeric_limits<double>::quiet_NaN();  // computed when needed
  };
  auto kadh = [&]() {
    if (st.cached_kadh != st.cached_kadh) {
      const double dmin_n = st.cached_dp_n - st.cached_fa / k2;
      st.cached_kadh = dmin_n <= 0.0 ? -1.0
                       : st.cached_fa > 0.0
                           ? st.cached_fa / pow_x(L, L.n_is_three_halves ? std::cbrt(dmin_n * dmin_n)
                                                                          : std::pow(dmin_n, 1.0 / L.n))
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
    if (ka >= 0.0) st.delta_p = std::min(st.delta_p, std::pow(dn + ka / k2 * pow_x(L, delta), 1.0 / L.n));
  }
  // Loading while λp^(1/n) δ is a new maximum of the plastic overlap (there the k1 curve
  // lies below the k2 line through δp).
  const bool loading = L.lambda_p_root * delta >= st.delta_p;
  if (loading) st.delta_p = L.lambda_p_root * delta;
  st.delta_prev = delta;
  EepaForce out;
  refresh();
  out.pull_off_n = -L.f0_n + st.cached_fa;
  if (loading) {
    st.branch = EepaBranch::loading;
    out.force_n = L.f0_n + k1 * dn;
    return out;
  }
  const double f_unload = k2 * (dn - st.cached_dp_n);
  if (f_unload < 0.0 && !reloading) {
    const double ka = kadh();
    if (ka >= 0.0) {
      const double f_adh = -ka * pow_x(L, delta);
      if (f_unload < f_adh) {
        st.branch = EepaBranch::adhesive;
        out.force_n = L.f0_n + f_adh;
        out.k_adh = ka;
        return out;
      }
    }
  }
  st.branch = EepaBranch::unloading;
  out.force_n = L.f0_n + f_unload;
  return out;
}

// Dimensionless damping factor γ such that a free head-on collision with the adhesion-free
// law of `c` (f0 = 0, Δγ = 0) rebounds with restitution c.restitution (DampingMode::total),
// or such that the elastic Hertz law would (DampingMode::viscous_only). The contact ODE
// m δ'' = −f(δ) − γ √(m k1) δ^((n−1)/2) δ' is scale-free, so γ depends on e, n, λp only.
double damping_gamma(const ContactParams& c);
// Restitution of that free collision for a given γ (integrated numerically).
double free_collision_restitution(const ContactParams& c, double gamma, bool elastic_hertz);

// E* and G* of a pair (Hertz, Mindlin): 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2,
// 1/G* = (2−ν1)/G1 + (2−ν2)/G2.
double effective_youngs_pa(const Material& a, const Material& b);
double effective_shear_pa(const Material& a, const Material& b);

}  // namespace rig::sim
