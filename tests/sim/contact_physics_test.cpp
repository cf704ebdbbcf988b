// Closed forms and conserved quantities through the full engine (Simulation::step).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rig/sim/simulation.hpp"

namespace rig::sim {
namespace {

constexpr double kR = 5e-3, kRho = 2700.0;

SimConfig config(NormalModel model, double e, double dgamma = 0.0, double f0 = 0.0, double mu = 0.0) {
  SimConfig c;
  // The closed forms below are checked at a stated stiffness (G = 10 MPa), not at whatever
  // the twin's default soil is: the step counts per contact they quote assume it.
  c.soil.shear_modulus_pa = 1.0e7;
  for (ContactParams* p : {&c.particle_particle, &c.particle_container, &c.particle_tool}) {
    p->model = model;
    p->restitution = e;
    p->surface_energy_j_m2 = dgamma;
    p->pull_off_force_n = f0;
    p->friction = mu;
    p->rolling_friction = 0.0;
  }
  c.base = false;
  c.gravity_m_s2 = 0.0;
  // 20 % of the Rayleigh step (paper §2.6)
  c.dt_s = 0.2 * rayleigh_time_step_s(kR, kRho, c.soil.shear_modulus_pa, c.soil.poisson);
  return c;
}

struct Collision {
  double restitution, max_overlap_m, contact_time_s;
};

// Two equal spheres approaching head-on at ±v/2.
Collision head_on(const SimConfig& c, double v) {
  Simulation s(c);
  s.set_density(kRho);
  s.add_particle(-kR - 1e-6, 0, 0, kR, v / 2, 0, 0);
  s.add_particle(kR + 1e-6, 0, 0, kR, -v / 2, 0, 0);
  double dmax = 0, t_in = -1, t_out = -1;
  for (int k = 0; k < 200000 && t_out < 0; ++k) {
    s.step();
    const auto& P = s.particles();
    const double d = 2 * kR - (P.x[1] - P.x[0]);
    if (d > 0 && t_in < 0) t_in = s.time_s() - c.dt_s * (d / (v * c.dt_s));
    if (d > 0) dmax = std::max(dmax, d);
    if (t_in >= 0 && d <= 0) t_out = s.time_s() + c.dt_s * (d / (v * c.dt_s));
  }
  const auto& P = s.particles();
  return {(P.vx[1] - P.vx[0]) / v, dmax, t_out - t_in};
}

TEST(Hertz, MaximumOverlapAndContactTimeMatchTheClosedForm) {
  SimConfig c = config(NormalModel::hertz_mindlin, 1.0);
  c.dt_s /= 20;  // resolve the contact finely: this checks the law, not the step
  const double v = 0.5;
  const Collision r = head_on(c, v);
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  const double ms = m / 2, rs = kR / 2;
  const double es = effective_youngs_pa(c.soil, c.soil);
  // Hertz: δmax = (15 m* v² / (16 E* √R*))^(2/5); t_c = 2.8683 (m*² / (R* E*² v))^(1/5).
  const double dmax = std::pow(15 * ms * v * v / (16 * es * std::sqrt(rs)), 0.4);
  const double tc = 2.8683 * std::pow(ms * ms / (rs * es * es * v), 0.2);
  EXPECT_NEAR(r.max_overlap_m, dmax, 0.002 * dmax);
  EXPECT_NEAR(r.contact_time_s, tc, 0.01 * tc);
  EXPECT_NEAR(r.restitution, 1.0, 1e-3);
}

TEST(Restitution, HeadOnCollisionGivesTheRequestedCoefficient) {
  // ±3 %, at the production time step (20 % Rayleigh, ~15 steps per contact at
  // 0.5 m/s), without adhesion: the values of Tables 6 and 7.
  for (double e : {0.45, 0.40, 0.35, 0.30}) {
    const Collision r = head_on(config(NormalModel::eepa, e), 0.5);
    EXPECT_NEAR(r.restitution, e, 0.03 * e) << "EEPA e=" << e;
  }
  for (double e : {0.9, 0.45, 0.3}) {
    const Collision r = head_on(config(NormalModel::hertz_mindlin, e), 0.5);
    EXPECT_NEAR(r.restitution, e, 0.03 * e) << "Hertz e=" << e;
  }
  // Velocity independence (the damping law is scale-free): 0.05–1 m/s, the range of impacts
  // in settling (free fall from the insertion column) and penetration.
  for (double v : {0.05, 1.0}) {
    const Collision r = head_on(config(NormalModel::eepa, 0.45), v);
    EXPECT_NEAR(r.restitution, 0.45, 0.03 * 0.45) << "v=" << v;
  }
}

TEST(Restitution, StronglyDampedContactsNeedAFinerStep) {
  // e = 0.1–0.2 lose 5–10 % at 20 % Rayleigh (explicit damping over ~15 steps); at 2.5 %
  // they are within ±3 %. Recorded here so that a change of integrator shows up.
  for (double e : {0.2, 0.1}) {
    SimConfig c = config(NormalModel::hertz_mindlin, e);
    c.dt_s /= 8;
    const Collision r = head_on(c, 0.5);
    EXPECT_NEAR(r.restitution, e, 0.03 * e) << "Hertz e=" << e;
  }
}

TEST(Restitution, SphereOnWallUsesRStarEqualsR) {
  for (double e : {0.35, 0.40}) {
    SimConfig c = config(NormalModel::eepa, e);
    c.base = true;
    Simulation s(c);
    s.set_density(kRho);
    s.add_particle(0, 0, kR + 1e-6, kR, 0, 0, -0.5);
    for (int k = 0; k < 20000 && s.particles().z[0] < kR + 2e-6; ++k) s.step();
    for (int k = 0; k < 20 ; ++k) s.step();
    EXPECT_NEAR(s.particles().vz[0] / 0.5, e, 0.03 * e);
  }
}

// Total energy with the Hertz elastic energy (2/5) k1 δ^(5/2) of every contact.
double total_energy(const Simulation& s) {
  const auto& P = s.particles();
  const auto& c = s.config();
  double e = s.kinetic_energy_j() + s.potential_energy_j();
  const double es = effective_youngs_pa(c.soil, c.soil), ew = effective_youngs_pa(c.soil, c.steel);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (c.base && P.z[i] < P.r[i]) e += 0.4 * hertz_k1(ew, P.r[i]) * std::pow(P.r[i] - P.z[i], 2.5);
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double d = P.r[i] + P.r[j] - std::hypot(P.x[i] - P.x[j], P.y[i] - P.y[j], P.z[i] - P.z[j]);
      if (d > 0) e += 0.4 * hertz_k1(es, P.r[i] * P.r[j] / (P.r[i] + P.r[j])) * std::pow(d, 2.5);
    }
  }
  return e;
}

double energy_drift(bool column_only, double dt_divisor) {
  SimConfig c = config(NormalModel::hertz_mindlin, 1.0);
  c.base = true;
  c.gravity_m_s2 = 9.80665;
  c.dt_s /= dt_divisor;
  Simulation s(c);
  s.set_density(kRho);
  s.add_particle(0, 0, kR - 2e-5, kR, 0, 0, 0.005);
  s.add_particle(0, 0, 3 * kR - 5e-5, kR, 0, 0, -0.005);
  s.add_particle(0, 0, 5 * kR - 8e-5, kR, 0, 0, 0.002);
  if (!column_only) s.add_particle(0.03, 0, 0.02, kR, -0.1, 0, 0);
  const double e0 = total_energy(s);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    s.step();
    if (k % 10 == 0) worst = std::max(worst, std::abs(total_energy(s) - e0) / e0);
  }
  return worst;
}

TEST(Energy, ElasticFrictionlessSystemConservesEnergy) {
  // e = 1, no friction, Hertz: a column of three spheres on the base under gravity, set
  // oscillating (contacts persist), at the production time step: |ΔE|/E < 1e-4 over
  // 10,000 steps (velocity Verlet is symplectic on the smooth part of the Hertz potential).
  EXPECT_LT(energy_drift(true, 1.0), 1e-4);
  // With a fourth sphere that falls 2 cm onto the base and hits the column (impacts at
  // ~0.6 m/s) the onset of each contact costs ~1e-4 at 15 steps per contact; at 5 %
  // Rayleigh (60 steps per contact) the drift is again < 1e-4.
  EXPECT_LT(energy_drift(false, 4.0), 1e-4);
}

TEST(Hertz, SphereRestingOnAPlaneSettlesAtTheHertzOverlap) {
  SimConfig c = config(NormalModel::hertz_mindlin, 0.3);
  c.base = true;
  c.gravity_m_s2 = 9.80665;
  Simulation s(c);
  s.set_density(kRho);
  s.add_particle(0, 0, kR + 1e-4, kR);
  for (int k = 0; k < 40000; ++k) s.step();
  const double m = s.particles().m[0];
  const double k1 = hertz_k1(effective_youngs_pa(c.soil, c.steel), kR);  // R* = R against a wall
  const double delta = std::pow(m * 9.80665 / k1, 2.0 / 3.0);
  EXPECT_NEAR(kR - s.particles().z[0], delta, 0.005 * delta);
}

TEST(Tool, ClosestPointAndNormalOnTheCone) {
  common::ConeGeometry g;
  ToolSurface t(g);
  t.set_tip_z(0.01);
  const double a = g.half_angle_rad();
  // A point at distance d outside the generatrix, at slant position s from the tip.
  const double s_m = 0.01, d = 0.002;
  const double rho = s_m * std::sin(a) + d * std::cos(a), h = s_m * std::cos(a) - d * std::sin(a);
  const SurfacePoint p = t.closest(rho / std::sqrt(2.0), rho / std::sqrt(2.0), 0.01 + h);
  EXPECT_NEAR(p.dist_m, d, 1e-12);
  EXPECT_NEAR(p.nx, std::cos(a) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.ny, std::cos(a) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.nz, -std::sin(a), 1e-12);
  EXPECT_NEAR(p.cz, 0.01 + s_m * std::cos(a), 1e-12);
  // Below the tip: the tip is the closest point.
  const SurfacePoint q = t.closest(0, 0, 0.005);
  EXPECT_NEAR(q.dist_m, 0.005, 1e-12);
  EXPECT_NEAR(q.nz, -1.0, 1e-12);
  // Beside the cylinder: radial distance.
  const SurfacePoint w = t.closest(0.02, 0, 0.01 + g.cone_height_mm() * 1e-3 + 0.01);
  EXPECT_NEAR(w.dist_m, 0.004, 1e-12);
  EXPECT_NEAR(w.nx, 1.0, 1e-12);
  // Inside: negative distance.
  EXPECT_LT(t.closest(0, 0, 0.01 + 0.02).dist_m, 0.0);
  // Table 3 geometry: 31.1 mm cone.
  EXPECT_NEAR(t.cone_height_m(), 0.0311, 0.0001);
  // First touch of a sphere on the axis: tip meets the sphere's top.
  EXPECT_NEAR(t.first_touch_tip_z(0, 0, 0.02, kR), 0.02 + kR, 1e-9);
}

// The tool pressed onto a heavy sphere resting on the base, then lifted: tension on the tool
// (negative axial force) only with surface energy.
double min_tool_force(double dgamma) {
  // e = 1 with the damping set on the elastic law: no viscous tension, so any pull on the
  // tool is adhesion.
  SimConfig c = config(NormalModel::eepa, 1.0, 0.0, 0.0, 0.5);
  for (ContactParams* p : {&c.particle_particle, &c.particle_container, &c.particle_tool})
    p->damping = DampingMode::viscous_only;
  c.particle_tool.surface_energy_j_m2 = dgamma;
  c.base = true;
  c.gravity_m_s2 = 9.80665;
  c.tool = common::ConeGeometry{};
  Simulation s(c);
  s.set_density(kRho * 100);  // heavy: the base holds it while the tool pulls
  s.add_particle(0, 0, kR, kR);
  const double v = 5e-3;  // m/s
  double z = 2 * kR + 1e-4, fmin = 0;
  for (int k = 0; k < 400000; ++k) {
    const bool down = k < 20000;
    z += (down ? -v : v) * c.dt_s;
    s.set_tool(z, down ? -v : v);
    s.step();
    if (!down) fmin = std::min(fmin, s.tool_force_z());
    if (z > 2 * kR + 2e-3) break;
  }
  return fmin;
}

TEST(Tool, SphereConeAdhesionOnlyWithSurfaceEnergy) {
  EXPECT_GE(min_tool_force(0.0), -1e-9);
  const double f = min_tool_force(1.0);
  EXPECT_LT(f, -1e-4);
}

}  // namespace
}  // namespace rig::sim
