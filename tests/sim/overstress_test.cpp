// The viscoplastic overstress (contact/viscous_overstress.hpp) against the closed forms
// of a Maxwell arm, df/dt = κ k1 dx/dt − f/τ: under a constant rate from rest
// f(t) = κ k1 ẋ τ (1 − e^(−t/τ)); held, f decays as e^(−t/τ). Then through the contact
// kernel on the EEPA law, where only virgin loading drives the arm.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "bed_internal.hpp"
#include "contact_kernel.hpp"
#include "rig/sim/contact/contact_model.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {
namespace {

ContactParams with_overstress(double kappa, double tau_s) {
  ContactParams c;
  c.overstress_ratio = kappa;
  c.overstress_relaxation_s = tau_s;
  return c;
}

// The exponential integrator is exact for a constant rate: what is left is rounding.
constexpr double kRel = 1e-10;

TEST(Overstress, ConstantRateFollowsTheMaxwellArmsClosedForm) {
  const double kappa = 3.0, tau = 0.5, dt = 1e-4, k1 = 2.0e5, xdot = 4e-6;  // x = δ^n, m^1.5/s
  const contact::ViscousOverstress arm(with_overstress(kappa, tau), "t", dt);
  double f = 0.0;
  for (int k = 1; k <= 40000; ++k) {  // to 8 τ
    arm.advance(f, k1, xdot * dt);
    if (k % 5000 == 0) {
      const double t = k * dt;
      const double expect = kappa * k1 * xdot * tau * (1.0 - std::exp(-t / tau));
      EXPECT_NEAR(f, expect, kRel * expect) << "t = " << t;
    }
  }
  // Far slower than τ the arm carries κ k1 ẋ τ; far faster it would carry κ k1 x.
  EXPECT_NEAR(f, kappa * k1 * xdot * tau, 1e-3 * f);
}

TEST(Overstress, HeldItRelaxesWithTheRelaxationTime) {
  const double tau = 0.8, dt = 2e-4;
  const contact::ViscousOverstress arm(with_overstress(2.0, tau), "t", dt);
  double f = 1.5;
  for (int k = 1; k <= 8000; ++k) arm.advance(f, 1e5, 0.0);
  const double expect = 1.5 * std::exp(-8000 * dt / tau);
  EXPECT_NEAR(f, expect, kRel * expect);
}

TEST(Overstress, OffByDefault) {
  const contact::ViscousOverstress arm(ContactParams{}, "t", 0.0);
  EXPECT_FALSE(arm.active());
}

// A head-on contact of two equal 10 mm spheres of 1.4 g along x (E* 8 MPa, G* 3 MPa).
constexpr double kPairMass = 0.7e-3;  // m* = m/2, kg
detail::ContactInput head_on_pair(const EepaContact& law, double dt) {
  detail::ContactInput in{};
  in.nx = 1.0;
  in.ri = in.rj = 5e-3;
  in.e_star = 8e6;
  in.g_star = 3e6;
  in.dt = dt;
  in.inv_ii = in.inv_ij = 1.0 / (0.4 * 1.4e-3 * 25e-6);
  detail::pair_constants(in, law, 2.5e-3, kPairMass);
  return in;
}

// Two equal spheres, x = δ^n growing at a constant rate, then receding at it: the kernel's
// normal force with the arm minus the same contact's without it is the arm's closed form,
// f_L e^(−t/τ) − κ k1 ẋ τ (1 − e^(−t/τ)) on the way back, held at 0 once that is negative.
TEST(Overstress, KernelAddsTheMaxwellArmToTheSpring) {
  const double dt = 1e-4, tau = 0.3, kappa = 4.0, xdot = 2e-6, n = 1.5;
  ContactParams c = with_overstress(kappa, tau);
  c.surface_energy_j_m2 = 0.0;
  c.pull_off_force_n = 0.0;
  c.friction = 0.0;
  c.rolling_friction = 0.0;
  ContactParams plain = c;
  plain.overstress_ratio = 0.0;
  const auto with = std::get<EepaContact>(make_law(c, "t", dt));
  const auto without = std::get<EepaContact>(make_law(plain, "t", dt));

  detail::ContactInput in = head_on_pair(with, dt);
  ContactHistory h_with, h_without;
  detail::ContactOutput o_with{}, o_without{};
  auto step = [&](double x) {
    in.delta = std::pow(x, 1.0 / n);
    detail::evaluate_contact(with, in, h_with, o_with);
    detail::evaluate_contact(without, in, h_without, o_without);
    return o_with.fx - o_without.fx;  // same velocity (0), same damping: the difference is the arm
  };
  const int n_load = 4000;
  double diff = 0.0;
  for (int k = 1; k <= n_load; ++k) diff = step(xdot * k * dt);
  const double loaded = kappa * in.k1 * xdot * tau * (1.0 - std::exp(-n_load * dt / tau));
  EXPECT_NEAR(diff, loaded, kRel * loaded);
  // Receding: the arm unloads at κ k1 and relaxes.
  const double t_back = 300 * dt;
  for (int k = 1; k <= 300; ++k) diff = step(xdot * (n_load - k) * dt);
  const double receding = loaded * std::exp(-t_back / tau) - kappa * in.k1 * xdot * tau * (1.0 - std::exp(-t_back / tau));
  ASSERT_GT(receding, 0.0);
  EXPECT_NEAR(diff, receding, kRel * loaded);
  // Further back the closed form turns negative: the overstress stays at 0 (no suction).
  for (int k = 301; k <= 2000; ++k) diff = step(xdot * (n_load - k) * dt);
  EXPECT_EQ(diff, 0.0);
  EXPECT_EQ(h_with.overstress_n, 0.0);
}

// A collision is far shorter than the relaxation time, so the arm acts there as an elastic
// spring beside the plastic EEPA one and would make the contact bouncier; the damping is
// solved with it (damping = total), so a free head-on collision of two equal spheres still
// rebounds at the restitution of Tables 6/7, whatever κ. Integrated here with the kernel
// (semi-implicit Euler on the pair's relative motion), independent of the solver's own.
TEST(Overstress, AFreeCollisionStillReboundsAtTheRestitution) {
  auto restitution = [](double kappa) {
    ContactParams c = with_overstress(kappa, 1.0);
    c.surface_energy_j_m2 = 0.0;
    c.pull_off_force_n = 0.0;
    const double dt = 2e-6, v = 0.5;
    const auto law = std::get<EepaContact>(make_law(c, "t", dt));
    detail::ContactInput in = head_on_pair(law, dt);
    ContactHistory h;
    detail::ContactOutput o{};
    double delta = 0.0, vrel = -v;  // vrel = d(separation)/dt: < 0 approaching
    for (int k = 0; k < 1000000; ++k) {
      delta -= vrel * dt;
      if (delta <= 0.0) break;
      in.delta = delta;
      in.vrx = vrel;
      detail::evaluate_contact(law, in, h, o);
      vrel += o.fx / kPairMass * dt;  // relative motion of the pair, reduced mass
    }
    return vrel / v;
  };
  const double e = ContactParams{}.restitution;
  EXPECT_NEAR(restitution(0.0), e, 0.01);
  for (double kappa : {0.5, 2.0, 8.0}) EXPECT_NEAR(restitution(kappa), e, 0.01) << "kappa " << kappa;
}

TEST(Overstress, RefusesNonsenseNamingTheKey) {
  auto refused = [](ContactParams c, const std::string& key) {
    try {
      make_law(c, "particle_tool", 1e-4);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find("particle_tool." + key) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused(with_overstress(-1.0, 1.0), "overstress_ratio"));
  EXPECT_TRUE(refused(with_overstress(1.0, 0.0), "overstress_relaxation_s"));
  EXPECT_TRUE(refused(with_overstress(1.0, std::nan("")), "overstress_relaxation_s"));
  EXPECT_TRUE(refused(with_overstress(60.0, 1.0), "overstress_ratio"));
  ContactParams hertz = with_overstress(1.0, 1.0);
  hertz.model = NormalModel::hertz_mindlin;
  hertz.surface_energy_j_m2 = 0.0;
  hertz.pull_off_force_n = 0.0;
  EXPECT_TRUE(refused(hertz, "overstress_ratio"));
  EXPECT_THROW(make_law(with_overstress(1.0, 1.0), "x", 0.0), std::invalid_argument);  // no time step
}

TEST(Overstress, TheStiffenedUnloadingLineShortensTheTimeStep) {
  TwinParams p;
  const double dt0 = detail::time_step_s(p, 2000.0, 5e-3);
  p.particle_tool.overstress_ratio = 2.0;  // (k2 + 2 k1)/k2 = 1 + 2 · 0.25 = 1.5
  EXPECT_NEAR(detail::time_step_s(p, 2000.0, 5e-3), dt0 / std::sqrt(1.5), 1e-15);
  p.particle_particle.overstress_ratio = 4.0;  // 1 + 4 · 0.25 = 2: the stiffest family sets it
  EXPECT_NEAR(detail::time_step_s(p, 2000.0, 5e-3), dt0 / std::sqrt(2.0), 1e-15);
}

TEST(Overstress, KeysRoundTripThroughTomlAndJson) {
  TwinParams p;
  p.set("particle_particle.overstress_ratio", "2.5");
  p.set("particle_tool.overstress_relaxation_s", "0.4");
  const TwinParams q = TwinParams::from_toml(p.to_toml());
  EXPECT_EQ(q.particle_particle.overstress_ratio, 2.5);
  EXPECT_EQ(q.particle_tool.overstress_relaxation_s, 0.4);
  const TwinParams r = TwinParams::from_json(p.to_json());
  EXPECT_EQ(r.particle_particle.overstress_ratio, 2.5);
}

}  // namespace
}  // namespace rig::sim
