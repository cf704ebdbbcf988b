// The contact sub-models of rig/sim/contact/ on their own: which model a family gets, the
// Coulomb cap of the tangential spring, the rolling torque's cap and direction.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "rig/sim/contact_laws.hpp"

namespace rig::sim {
namespace {

TEST(ContactModel, TheFamilysModelPicksTheNormalLaw) {
  ContactParams c;
  EXPECT_TRUE(std::holds_alternative<EepaContact>(make_law(c, "x")));
  c.model = NormalModel::hertz_mindlin;
  c.surface_energy_j_m2 = 0.0;
  c.pull_off_force_n = 0.0;
  c.restitution = 0.9;
  EXPECT_TRUE(std::holds_alternative<HertzMindlinContact>(make_law(c, "x")));
  c.pull_off_force_n = -0.01;  // Hertz has no adhesion
  EXPECT_THROW(make_law(c, "x"), std::invalid_argument);
}

TEST(TangentialSpring, SlidesAtTheCoulombLimitAndKeepsTheSpringThere) {
  ContactParams c;
  c.friction = 0.5;
  const contact::TangentialSpring t(c, "x");
  ShearDisplacement s;
  // Normal along z, sliding along x at 1 m/s for 1 ms against k_t = 1e4 N/m: the spring
  // alone would give 10 N; the limit is μ (f_hys + pull-off) = 0.5 × (1 + 0.2) N.
  const auto f = t.force(s, 0, 0, 1, 1.0, 0, 0, 0.0, 1e-3, 1e4, 0.0, 0.0, 1.0, 0.2);
  EXPECT_NEAR(std::hypot(f.x, f.y), 0.6, 1e-12);
  EXPECT_LT(f.x, 0.0);  // opposes the sliding
  EXPECT_NEAR(s.sx, 0.6 / 1e4, 1e-15);  // spring shortened to the limit
  // At pull-off (f_hys = −pull-off) the contact carries no tangential force.
  ShearDisplacement s2;
  const auto g = t.force(s2, 0, 0, 1, 1.0, 0, 0, 0.0, 1e-3, 1e4, 0.0, 0.0, -0.2, 0.2);
  EXPECT_EQ(g.x, 0.0);
}

TEST(RollingResistance, ConstantTorqueOpposesTheRotationAndCannotReverseItInOneStep) {
  ContactParams c;
  c.rolling_friction = 0.3;
  c.rolling_model = RollingModel::constant_torque;
  const contact::RollingResistance roll(c, "x");
  contact::RollingTorques t;
  RollingSpring unused;
  // Fast rotation: the full torque μr |f| R opposite ω.
  roll.torque(t, unused, 0, 0, 1, 0, 10.0, 0, 2.0, 0.0, 1e-3, 1e-3, 1e-3, 1.0, 1.0, 1e-6);
  EXPECT_NEAR(t.mry, -0.3 * 2.0 * 1e-3, 1e-15);
  EXPECT_NEAR(t.mjy, 0.3 * 2.0 * 1e-3, 1e-15);
  // Slow rotation: capped so that one step of both torques only stops it.
  roll.torque(t, unused, 0, 0, 1, 0, 1e-6, 0, 2.0, 0.0, 1e-3, 1e-3, 0.0, 1.0, 0.0, 10.0);
  EXPECT_NEAR(-t.mry * 1.0 * 10.0, 1e-6, 1e-18);  // Δω = dt T / I = ω
  EXPECT_EQ(t.mjy, 0.0);  // a surface takes no torque
}

TEST(RollingResistance, ElasticPlasticSpringBuildsUpToEquationFiveAndStaysInTheTangentPlane) {
  ContactParams c;
  c.rolling_friction = 0.3;
  c.rolling_model = RollingModel::elastic_plastic;
  c.rolling_damping_ratio = 0.0;
  const contact::RollingResistance roll(c, "x");
  contact::RollingTorques t;
  RollingSpring s;
  // Normal along z; relative rotation about y at 1e-3 rad/s for 1 ms steps against
  // k_r = k_t R*² = 1e4 × (2.5e-3)² = 0.0625 N·m/rad: 6.25e-8 N·m a step, opposite ω.
  const double kr = 1e4 * 2.5e-3 * 2.5e-3;
  roll.torque(t, s, 0, 0, 1, 0, 1e-3, 0, 2.0, 1e4, 2.5e-3, 5e-3, 5e-3, 1.0, 1.0, 1e-3);
  EXPECT_NEAR(t.mry, -kr * 1e-6, 1e-20);
  EXPECT_NEAR(t.mjy, kr * 1e-6, 1e-20);
  // A twist about the normal is not rolling: no torque from it.
  RollingSpring twist;
  roll.torque(t, twist, 0, 0, 1, 0, 0, 5.0, 2.0, 1e4, 2.5e-3, 5e-3, 5e-3, 1.0, 1.0, 1e-3);
  EXPECT_EQ(t.mrz, 0.0);
  // Sustained rolling: the spring is capped at μr |f| R = 0.3 × 2 N × 5 mm (paper eq. 5).
  for (int k = 0; k < 100000; ++k) roll.torque(t, s, 0, 0, 1, 0, 1.0, 0, 2.0, 1e4, 2.5e-3, 5e-3, 5e-3, 1.0, 1.0, 1e-3);
  EXPECT_NEAR(t.mry, -0.3 * 2.0 * 5e-3, 1e-15);
}

// One rotational degree of freedom (a sphere held on a plane, I = 1.43e-8 kg·m², the 10 mm
// soil sphere) under a steady applied torque M below the cap, integrated like the engine
// (semi-implicit Euler). The spring holds it at the closed-form deflection θ = M / k_r and
// at rest; the capped constant torque lets it creep at ω = M dt / I for ever.
struct Held {
  double theta, omega;
};
Held hold_against_torque(RollingModel model, double applied_nm, int steps, double dt) {
  ContactParams c;
  c.rolling_friction = 0.3;
  c.rolling_model = model;
  const contact::RollingResistance roll(c, "x");
  const double inertia = 1.43e-8;
  double theta = 0.0, omega = 0.0;
  RollingSpring s;
  contact::RollingTorques t;
  for (int k = 0; k < steps; ++k) {
    roll.torque(t, s, 0, 0, 1, 0, omega, 0, 2.0, 1e4, 5e-3, 5e-3, 0.0, 1.0 / inertia, 0.0, dt);
    omega += (applied_nm + t.mry) / inertia * dt;
    theta += omega * dt;
  }
  return {theta, omega};
}

TEST(RollingResistance, ElasticPlasticHoldsASteadyTorqueAtRestWhereTheConstantTorqueCreeps) {
  const double dt = 5.56e-5, applied = 1e-3;  // cap: 0.3 × 2 N × 5 mm = 3e-3 N·m
  const double kr = 1e4 * 5e-3 * 5e-3;       // R* = R against a surface
  const Held ep = hold_against_torque(RollingModel::elastic_plastic, applied, 200000, dt);
  EXPECT_NEAR(ep.theta, applied / kr, 0.01 * applied / kr);
  EXPECT_LT(std::abs(ep.omega), 1e-6);
  const Held cdt = hold_against_torque(RollingModel::constant_torque, applied, 200000, dt);
  EXPECT_NEAR(cdt.omega, applied * dt / 1.43e-8, 1e-3 * applied * dt / 1.43e-8);  // 3.9 rad/s
  EXPECT_GT(cdt.theta, 100 * ep.theta);
}

TEST(RollingResistance, BadDampingRatioIsRefusedByName) {
  ContactParams c;
  c.rolling_damping_ratio = 1.5;
  try {
    contact::RollingResistance roll(c, "particle_tool");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle_tool.rolling_damping_ratio"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rig::sim
