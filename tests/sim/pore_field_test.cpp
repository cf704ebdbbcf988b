// The excess pore pressure field (rig/sim/pore_field.hpp) against consolidation theory's
// closed forms and its conserved quantities.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rig/sim/pore_field.hpp"
#include "rig/sim/simulation.hpp"
#include "rig/sim/twin.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {
constexpr double kPi = std::numbers::pi;

// Terzaghi's one-dimensional consolidation of a layer H drained at the top and sealed at
// the base, from a uniform excess pressure u0 (Terzaghi 1943): with M_m = (2m + 1)π/2 and
// T = c_v t / H², the mean pressure is u0 Σ 2/M_m² e^(−M_m² T) and the pressure at the
// base u0 Σ (2/M_m) sin(M_m) e^(−M_m² T).
double terzaghi_mean(double t_v) {
  double s = 0;
  for (int m = 0; m < 200; ++m) {
    const double mm = (2 * m + 1) * kPi / 2;
    s += 2 / (mm * mm) * std::exp(-mm * mm * t_v);
  }
  return s;
}
double terzaghi_base(double t_v) {
  double s = 0;
  for (int m = 0; m < 200; ++m) {
    const double mm = (2 * m + 1) * kPi / 2;
    s += 2 / mm * std::sin(mm) * std::exp(-mm * mm * t_v);
  }
  return s;
}

PoreFieldConfig config(double m_pa, double cv, double cell_m) {
  PoreFieldConfig c;
  c.storage_modulus_pa = m_pa;
  c.consolidation_m2_s = cv;
  c.radius_m = 0.044;
  c.drained_level_m = 0.04;
  c.cell_m = cell_m;
  return c;
}

TEST(PoreField, ConsolidatesAsTerzaghiOneDimensional) {
  const double cv = 1e-4, h = 0.04, u0 = 1000;
  PoreField f(config(1e6, cv, 1e-3), nullptr);
  f.set_uniform_pressure(u0);
  double t = 0;
  for (double t_v : {0.05, 0.2, 0.5, 1.0}) {
    const double until = t_v * h * h / cv;
    while (t < until - 1e-12) {
      const double dt = std::min(1e-3, until - t);
      f.drain(dt);
      t += dt;
    }
    // 1 mm cells in a 40 mm layer: within 1.5 % of u0 (the discretization; the series has
    // converged to 1e-12).
    EXPECT_NEAR(f.mean_pressure_pa() / u0, terzaghi_mean(t_v), 0.015) << "T = " << t_v;
    // The base node sits half a cell above the base.
    const double depth = h - f.node_z_m(0);
    double base = 0;
    for (int m = 0; m < 200; ++m) {
      const double mm = (2 * m + 1) * kPi / 2;
      base += 2 / mm * std::sin(mm * depth / h) * std::exp(-mm * mm * t_v);
    }
    EXPECT_NEAR(f.pressure_pa(10, 0) / u0, base, 0.015) << "T = " << t_v;
    EXPECT_NEAR(base, terzaghi_base(t_v), 0.01);
    // One-dimensional: the same at every radius.
    EXPECT_NEAR(f.pressure_pa(0, 0), f.pressure_pa(f.radial_nodes() - 1, 0), 1e-9 * u0);
  }
}

TEST(PoreField, DrainageOnlyThroughTheSurfaceConservesWater) {
  // A pressure bump in the middle of a sealed-sided layer spreads; what the field holds
  // falls only by what leaves through the drained surface, so it never rises and the
  // nodes' volume-weighted sum is conserved by each internal exchange.
  PoreField f(config(1e6, 1e-4, 4e-3), nullptr);
  Particles p;
  p.resize(1);
  p.x[0] = 0.02; p.y[0] = 0; p.z[0] = 0.012; p.r[0] = 5e-3;
  f.reset_reference(Particles{}, 1.0);
  f.advance(p, 1.0, 0.0);  // the particle appears: its volume raises the pressure
  const double v_particle = 4.0 / 3.0 * kPi * 125e-9;
  EXPECT_NEAR(f.stored_volume_m3(), v_particle, 1e-12 * v_particle + 1e-18);
  double before = f.stored_volume_m3();
  for (int k = 0; k < 50; ++k) {
    f.drain(2e-3);
    const double now = f.stored_volume_m3();
    EXPECT_LE(now, before * (1 + 1e-12));
    before = now;
  }
  EXPECT_GT(before, 0.5 * v_particle);  // 0.1 s: little has reached the surface yet
}

TEST(PoreField, AParticleStandsForItsGrainsAndTheirShareOfThePores) {
  // Biot: the skeleton's volumetric strain is Δφ / φ0, so one more particle in a bed of
  // solid fraction φ0 stores V_p / φ0 of water (undrained).
  PoreField f(config(1e6, 1e-8, 11e-3), nullptr);
  Particles bed;
  const int n = 100;
  bed.resize(n);
  for (int i = 0; i < n; ++i) {
    bed.x[i] = 0.03 * std::cos(i * 0.7);
    bed.y[i] = 0.03 * std::sin(i * 0.7);
    bed.z[i] = 0.003 + 0.0003 * i;
    bed.r[i] = 5e-3;
  }
  f.reset_reference(bed, 1.0);
  const double vp = 4.0 / 3.0 * kPi * 125e-9;
  const double phi0 = n * vp / (kPi * 0.044 * 0.044 * 0.04);
  Particles more = bed;
  more.resize(n + 1);
  more.x[n] = 0.01; more.y[n] = 0.0; more.z[n] = 0.02; more.r[n] = 5e-3;
  f.advance(more, 1.0, 0.0);
  EXPECT_NEAR(f.stored_volume_m3() / (vp / phi0), 1.0, 1e-9);
}

TEST(PoreField, UndrainedToolHoldsItsVolumeAndTheWorkDoneOnIt) {
  common::ConeGeometry cone;  // Table 3: Ø32 mm, 54.4°
  ToolSurface tool(cone);
  const double m_pa = 1e5;
  PoreField f(config(m_pa, 1e-8, 11e-3), &tool);
  Particles empty;
  double tip = 0.05;
  f.reset_reference(empty, tip);
  double work = 0, force = f.add_forces(empty, tip);
  const double step = 1e-5;
  while (tip > 0.005) {
    tip -= step;
    f.advance(empty, tip, 0.0);
    const double next = f.add_forces(empty, tip);
    work += 0.5 * (force + next) * step;  // the driver pushes down against +z
    force = next;
  }
  // What the tool displaced on the undrained nodes is all stored (no drainage); what the
  // surface node took has drained.
  EXPECT_NEAR(f.stored_volume_m3(), f.tool_volume_held_m3(tip), 1e-9 * f.tool_volume_held_m3(tip));
  EXPECT_LT(f.tool_volume_held_m3(tip), f.tool_volume_below_m3(tip));
  // The cone and 4 mm of its cylinder below the 40 mm surface: Vcone + π Rb² 4 mm, to the
  // slicing's 0.1 %.
  const double rb = 0.016, hc = tool.cone_height_m();
  const double v_exact = kPi * rb * rb * hc / 3 + kPi * rb * rb * (0.04 - tip - hc);
  EXPECT_NEAR(f.tool_volume_below_m3(tip) / v_exact, 1.0, 1e-3);
  EXPECT_GT(force, 0.0);  // the water pushes the tool back up
  // The work done against the pore pressure is the energy the field stores (1 %: the
  // trapezoidal rule over 10 µm steps on a piecewise-smooth force).
  EXPECT_NEAR(work / f.stored_energy_j(), 1.0, 0.01);
}

TEST(PoreField, ParticleForceIsTheGradientOfTheStoredEnergy) {
  PoreField f(config(2e5, 1e-8, 11e-3), nullptr);
  Particles p;
  p.resize(2);
  p.x[0] = 0.0; p.y[0] = 0.0; p.z[0] = 0.008; p.r[0] = 5e-3;  // a fixed particle makes a pressure
  p.x[1] = 0.006; p.y[1] = 0.004; p.z[1] = 0.017; p.r[1] = 5e-3;
  f.reset_reference(Particles{}, 1.0);
  f.advance(p, 1.0, 0.0);
  // Move particle 1 along a diagonal; −F · dx integrates to the stored energy's change.
  const double dx = 2e-6, dy = -1e-6, dz = 1.5e-6;
  double work = 0, e0 = f.stored_energy_j();
  auto field_forces = [&] {
    for (auto* v : {&p.fx, &p.fy, &p.fz}) std::fill(v->begin(), v->end(), 0.0);
    f.add_forces(p, 1.0);
  };
  for (int k = 0; k < 4000; ++k) {
    field_forces();
    const double fx = p.fx[1], fy = p.fy[1], fz = p.fz[1];
    p.x[1] += dx; p.y[1] += dy; p.z[1] += dz;
    f.advance(p, 1.0, 0.0);
    field_forces();
    work -= 0.5 * ((fx + p.fx[1]) * dx + (fy + p.fy[1]) * dy + (fz + p.fz[1]) * dz);
  }
  const double de = f.stored_energy_j() - e0;
  ASSERT_GT(std::abs(de), 1e-9);
  EXPECT_NEAR(work / de, 1.0, 0.01);
}

TEST(PoreField, RefusesNonsenseNamingTheKey) {
  EXPECT_THROW(PoreField(config(0, 1e-4, 11e-3), nullptr), std::invalid_argument);
  try {
    PoreField(config(1e5, -1, 11e-3), nullptr);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pore.consolidation_m2_s"), std::string::npos) << e.what();
  }
  TwinParams p = TwinParams::named("sandy-loam");
  p.pore.storage_modulus_pa = -1;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pore.storage_modulus_pa"), std::string::npos) << e.what();
  }
  p.pore.storage_modulus_pa = 1e5;
  p.pore.cell_mm = 0.5;
  EXPECT_THROW(validate(p), std::invalid_argument);
  // The extraction speed-up was measured quasi-static without the field only.
  p.pore.cell_mm = 11;
  validate(p);
  p.replay.extraction_speedup = 10;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pore.storage_modulus_pa = 0"), std::string::npos) << e.what();
  }
  p.replay.allow_unvalidated_speedup = true;
  validate(p);
}

TEST(PoreField, TooStiffForTheTimeStepIsRefused) {
  SimConfig c;
  c.dt_s = 1e-4;
  Simulation sim(c);
  sim.add_particle(0, 0, 0.005, 5e-3);
  PoreFieldConfig pc = config(1e8, 1e-4, 2e-3);
  try {
    sim.start_pore_field(pc);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pore.storage_modulus_pa"), std::string::npos) << e.what();
  }
}

TEST(PoreField, TheStabilityCheckCountsTheBedsSolidFraction) {
  // A particle stands for V_p/φ0 of mixture, so the field's stiffness on it grows as 1/φ0²:
  // an M that is stable for a lone particle is not for the same particle in a bed.
  SimConfig c;
  c.dt_s = 1e-4;
  PoreFieldConfig pc = config(1.0, 1e-4, 11e-3);
  const double k_per_pa = PoreField(pc, nullptr).particle_stiffness_n_m(5e-3);
  const double mass = 2700 * 4.0 / 3.0 * kPi * 125e-9;
  pc.storage_modulus_pa = std::pow(0.8 / c.dt_s, 2) * mass / k_per_pa;  // ω dt = 0.8 alone (the limit is 1)
  Simulation lone(c);
  lone.add_particle(0.01, 0, 0.01, 5e-3);
  EXPECT_NO_THROW(lone.start_pore_field(pc));
  Simulation bed(c);
  for (int i = 0; i < 60; ++i) bed.add_particle(0.03 * std::cos(i), 0.03 * std::sin(i), 0.005 + 0.0005 * i, 5e-3);
  EXPECT_THROW(bed.start_pore_field(pc), std::invalid_argument);  // φ0 = 0.13: ω dt ≈ 6
}

TEST(PoreField, ReplayCarriesThePorePressureOnTheTool) {
  using namespace testing;
  TwinParams p = small_params();
  p.replay.extraction_window_mm = 0.5;  // the push-in is what the field changes
  const Bed bed = settle_bed(p, small_specimen(), 1);
  const TwinRun dry = run_on_bed(bed, p, small_method());
  p.pore.storage_modulus_pa = 2e5;
  p.pore.consolidation_m2_s = 1e-6;  // undrained over the 0.6 s push
  p.pore.cell_mm = 5;
  const TwinRun wet = run_on_bed(bed, p, small_method());
  // The same bed and motion with the field: a different curve, and the stored parameters
  // say so.
  EXPECT_NE(wet.peaks.compressive_n, dry.peaks.compressive_n);
  // The water's part of the force at the push-in's peak is reported, and only with the field.
  EXPECT_EQ(dry.pore_force_at_compressive_peak_n, 0.0);
  EXPECT_NE(wet.pore_force_at_compressive_peak_n, 0.0);
  EXPECT_LT(std::abs(wet.pore_force_at_compressive_peak_n), 2 * wet.peaks.compressive_n);
  EXPECT_NE(wet.metadata_json.find("pore_at_compressive_peak"), std::string::npos);
  EXPECT_NE(wet.metadata_json.find("\"storage_modulus_pa\":200000.0"), std::string::npos) << wet.metadata_json;
}

}  // namespace
}  // namespace rig::sim
