// The EEPA normal law (contact/eepa_normal.hpp) against its branch equations (Thakur et
// al. 2014; paper §2.4 eqs. 1–3), evaluated independently here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rig/sim/contact_laws.hpp"

namespace rig::sim {
namespace {

ContactParams eepa(double dgamma, double f0) {
  ContactParams c;
  c.surface_energy_j_m2 = dgamma;
  c.pull_off_force_n = f0;
  c.restitution = 0.3;
  return c;
}

EepaForce spring(const contact::EepaNormal& L, double k1, double ri, double rj, double d, EepaState& st) {
  return L.force(k1, ri, rj, d, std::sqrt(d), st);
}

constexpr double kTol = 1e-12;  // relative: the same formulas, different evaluation order

TEST(Eepa, ContactRadiusIsTheLensOfTheUndeformedBodies) {
  const double R = 5e-3, d = 1e-4;
  EXPECT_NEAR(contact_radius_m(R, R, d), std::sqrt(R * d - d * d / 4), 1e-15);  // equal spheres
  EXPECT_NEAR(contact_radius_m(R, 0.0, d), std::sqrt(2 * R * d - d * d), 1e-15);  // sphere–wall
  EXPECT_EQ(contact_radius_m(R, R, 0.0), 0.0);
}

TEST(Eepa, CycleFollowsTheBranchEquations) {
  const ContactParams c = eepa(0.5, -0.05);
  const contact::EepaNormal L(c, "test");
  const double R = 5e-3, k1 = hertz_k1(1.5e7, R / 2), k2 = k1 / (1 - 0.75), n = 1.5, X = 5;
  EXPECT_NEAR(L.k2_over_k1, 4.0, 1e-15);
  EepaState st;
  // Loading: f0 + k1 δ^n, δp = λp^(1/n) δ.
  double dmax = 0;
  for (double d = 1e-6; d <= 2e-4; d += 1e-6) {
    const auto f = spring(L, k1, R, R, d, st);
    EXPECT_NEAR(f.force_n, -0.05 + k1 * std::pow(d, n), kTol * k1 * std::pow(d, n) + 1e-15);
    EXPECT_EQ(st.branch, EepaBranch::loading);
    dmax = d;
  }
  const double dp = std::pow(0.75, 1 / n) * dmax;
  EXPECT_NEAR(st.delta_p, dp, 1e-15);
  // Unloading: f0 + k2 (δ^n − δp^n) down to δ_min, where f − f0 = −(3/2)πΔγa(δp).
  const double a = std::sqrt(R * dp - dp * dp / 4);
  const double fa = 1.5 * std::numbers::pi * 0.5 * a;
  const double dmin = std::pow(std::pow(dp, n) - fa / k2, 1 / n);
  const double kadh = fa / std::pow(dmin, X);
  ASSERT_GT(dmin, 0.0);
  bool saw_unloading = false, saw_adhesive = false;
  double d = dmax;
  double last_adh_d = 0;
  for (; d > 0.2 * dmin; d -= 2e-7) {
    const auto f = spring(L, k1, R, R, d, st);
    const double unload = -0.05 + k2 * (std::pow(d, n) - std::pow(dp, n));
    const double adhesive = -0.05 - kadh * std::pow(d, X);
    if (d > dmin * (1 + 1e-9)) {
      EXPECT_NEAR(f.force_n, unload, 1e-9) << d;
      saw_unloading |= st.branch == EepaBranch::unloading;
    } else if (d < dmin * (1 - 1e-9)) {
      EXPECT_NEAR(f.force_n, adhesive, 1e-9) << d;
      EXPECT_EQ(st.branch, EepaBranch::adhesive);
      saw_adhesive = true;
      last_adh_d = d;
    }
    EXPECT_NEAR(f.pull_off_n, 0.05 + fa, 1e-12);
  }
  EXPECT_TRUE(saw_unloading);
  EXPECT_TRUE(saw_adhesive);
  // Reloading from the adhesive branch: δp^n = δ^n + (k_adh/k2) δ^X, the k2 line through
  // the current point, so the force is continuous.
  const double d_prev = st.delta_prev;
  const double f_before = -0.05 - kadh * std::pow(d_prev, X);
  const double d_up = d_prev + 1e-7;
  const auto f = spring(L, k1, R, R, d_up, st);
  const double dp_new = std::pow(std::pow(d_up, n) + kadh / k2 * std::pow(d_up, X), 1 / n);
  EXPECT_NEAR(st.delta_p, dp_new, 1e-15);
  EXPECT_NEAR(f.force_n, -0.05 - kadh * std::pow(d_up, X), 1e-12);
  EXPECT_NEAR(f.force_n, f_before, 1e-4 * std::abs(f_before));
  EXPECT_EQ(st.branch, EepaBranch::unloading);
  (void)last_adh_d;
  // ... and further reloading goes up the k2 line, then joins the loading curve.
  const auto g = spring(L, k1, R, R, d_up + 1e-6, st);
  EXPECT_NEAR(g.force_n, -0.05 + k2 * (std::pow(d_up + 1e-6, n) - std::pow(dp_new, n)), 1e-12);
  const auto h = spring(L, k1, R, R, 3e-4, st);
  EXPECT_EQ(st.branch, EepaBranch::loading);
  EXPECT_NEAR(h.force_n, -0.05 + k1 * std::pow(3e-4, n), 1e-9);
}

// Regression (a NaN in a ten-seed calibration, loam 20 %): a light contact whose δ_min is
// tiny has an enormous k_adh = (3/2)πΔγa / δ_min^X. When one step of reloading from the
// adhesive branch carries δ past δ_min, the point is no longer on that branch; resetting δp
// from k_adh δ^X there raised δp (and the tension k2 δp^n) by (δ/δ_min)^X — here 20^5 — and
// the wall contact of that run threw the particle out at 10^6 m/s. The force must stay
// between the most tensile value the contact can carry, f0 − (3/2)πΔγa(δp), and loading.
TEST(Eepa, ReloadingPastDeltaMinInOneStepKeepsTheForceBounded) {
  const double dg = 0.5, f0 = -0.05, R = 5e-3, n = 1.5;
  const contact::EepaNormal L(eepa(dg, f0), "test");
  const double k1 = hertz_k1(1.5e7, R / 2), k2 = k1 / (1 - 0.75);
  // The loading overlap whose δp has the smallest positive δ_min (scan; closed forms above).
  auto dmin_of = [&](double dmax) {
    const double dp = std::pow(0.75, 1 / n) * dmax;
    const double fa = 1.5 * std::numbers::pi * dg * std::sqrt(R * dp - dp * dp / 4);
    const double dmin_n = std::pow(dp, n) - fa / k2;
    return dmin_n > 0 ? std::pow(dmin_n, 1 / n) : -1.0;
  };
  double dmax = 0, best = 1;
  for (double d = 1e-9; d < 1e-5; d *= 1.0001) {
    const double m = dmin_of(d);
    if (m > 0 && m / d < best) best = m / d, dmax = d;
  }
  ASSERT_GT(dmax, 0.0);
  const double dmin = dmin_of(dmax);
  ASSERT_LT(dmin, 0.05 * dmax) << "scan did not find a light contact";
  EepaState st;
  spring(L, k1, R, R, dmax, st);                  // loading
  const double dp = st.delta_p;
  const auto on_branch = spring(L, k1, R, R, 0.5 * dmin, st);  // unload onto the adhesive branch
  ASSERT_EQ(st.branch, EepaBranch::adhesive);
  const double most_tensile = f0 - (on_branch.pull_off_n + f0);     // f0 − (3/2)πΔγa(δp)
  // One step of reloading to 20 δ_min (still below δp: unloading territory).
  const double d = 20 * dmin;
  ASSERT_LT(std::pow(d, n), std::pow(dp, n));
  const auto f = spring(L, k1, R, R, d, st);
  EXPECT_LE(st.delta_p, dp * (1 + 1e-12)) << "reloading must not raise the plastic overlap";
  EXPECT_GE(f.force_n, most_tensile - 1e-12);
  EXPECT_LE(f.force_n, f0 + k1 * std::pow(d, n));
  // It is back on the k2 line of the old δp.
  EXPECT_NEAR(f.force_n, f0 + k2 * (std::pow(d, n) - std::pow(dp, n)), 1e-12);
}

TEST(Eepa, WithoutSurfaceEnergyTheTensionIsF0Only) {
  const contact::EepaNormal L(eepa(0.0, -0.02), "test");
  const double R = 5e-3, k1 = hertz_k1(1.5e7, R);
  EepaState st;
  for (double d = 1e-6; d <= 1e-4; d += 1e-6) spring(L, k1, R, 0.0, d, st);
  for (double d = 1e-4; d > 0; d -= 1e-6) {
    const auto f = spring(L, k1, R, 0.0, d, st);
    EXPECT_GE(f.force_n, -0.02 - 1e-12) << d;
  }
}

TEST(Eepa, ValidationNamesTheKey) {
  auto bad = [](auto mutate, const char* key) {
    ContactParams c;
    mutate(c);
    try {
      make_law(c, "particle_tool");
      ADD_FAILURE() << "no error for " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("particle_tool.") + key), std::string::npos) << e.what();
    }
  };
  bad([](ContactParams& c) { c.plasticity_ratio = 1.0; }, "plasticity_ratio");
  bad([](ContactParams& c) { c.plasticity_ratio = -0.1; }, "plasticity_ratio");
  bad([](ContactParams& c) { c.surface_energy_j_m2 = -0.1; }, "surface_energy_j_m2");
  bad([](ContactParams& c) { c.pull_off_force_n = 0.1; }, "pull_off_force_n");
  bad([](ContactParams& c) { c.restitution = 0.0; }, "restitution");
  bad([](ContactParams& c) { c.restitution = 1.2; }, "restitution");
  bad([](ContactParams& c) { c.friction = -1; }, "friction");
  bad([](ContactParams& c) { c.tensile_exponent = 0; }, "tensile_exponent");
  bad([](ContactParams& c) { c.slope_exponent = std::nan(""); }, "slope_exponent");
  // λp = 0.75 hysteresis alone gives e ≈ 0.46: a higher e cannot be had with "total" damping.
  bad([](ContactParams& c) { c.restitution = 0.9; }, "restitution");
  ContactParams ok;
  ok.restitution = 0.9;
  ok.damping = DampingMode::viscous_only;
  EXPECT_NO_THROW(make_law(ok, "x"));
}

}  // namespace
}  // namespace rig::sim
