// The contact sub-models of rig/sim/contact/ on their own: which model a family gets, the
// Coulomb cap of the tangential spring, the rolling torque's cap and direction.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(RollingResistance, OpposesTheRotationAndCannotReverseItInOneStep) {
  ContactParams c;
  c.rolling_friction = 0.3;
  const contact::RollingResistance roll(c, "x");
  contact::RollingTorques t;
  // Fast rotation: the full torque μr |f| R opposite ω.
  roll.torque(t, 0, 10.0, 0, 2.0, 1e-3, 1e-3, 1.0, 1.0, 1e-6);
  EXPECT_NEAR(t.mry, -0.3 * 2.0 * 1e-3, 1e-15);
  EXPECT_NEAR(t.mjy, 0.3 * 2.0 * 1e-3, 1e-15);
  // Slow rotation: capped so that one step of both torques only stops it.
  roll.torque(t, 0, 1e-6, 0, 2.0, 1e-3, 0.0, 1.0, 0.0, 10.0);
  EXPECT_NEAR(-t.mry * 1.0 * 10.0, 1e-6, 1e-18);  // Δω = dt T / I = ω
  EXPECT_EQ(t.mjy, 0.0);  // a surface takes no torque
}

}  // namespace
}  // namespace rig::sim
