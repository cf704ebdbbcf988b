// Density (mass) scaling of the replay (NumericsParams::density_scale): inertia × s, weight
// kept. Checked against closed forms: the step grows as √s (the Rayleigh step goes as √ρ);
// the weight a resting sphere puts on the base is its physical m g whatever s; the inertial
// number the run reports is γ̇ d √(ρ s / p) of its own peaks. A scaled run past the bound
// fails; an unscaled one only reports it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "rig/sim/simulation.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {

TwinParams quick_params() {
  auto p = testing::small_params();
  p.replay.extraction_speedup = 20;
  p.replay.allow_unvalidated_speedup = true;
  p.replay.extraction_window_mm = 1.0;
  return p;
}

TEST(DensityScaling, TheStepGrowsAsTheSquareRootOfTheScale) {
  auto p = quick_params();
  const Bed bed = settle_bed(p, testing::small_specimen(), 3);
  const TwinRun plain = run_on_bed(bed, p, testing::small_method(2.0));
  p.numerics.density_scale = 16;
  p.numerics.inertial_number_max = 0.5;  // this small fast bed is far from quasi-static; the step is what is tested
  const TwinRun scaled = run_on_bed(bed, p, testing::small_method(2.0));
  EXPECT_NEAR(scaled.dt_s / plain.dt_s, 4.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(plain.steps) / static_cast<double>(scaled.steps), 4.0, 0.01);
  const auto meta = nlohmann::json::parse(scaled.metadata_json).at("inertial_number");
  EXPECT_EQ(meta.at("density_scale").get<double>(), 16.0);
  EXPECT_EQ(meta.at("max").get<double>(), 0.5);
}

// Inertia × s, gravity ÷ s and the step × √s map every trajectory onto the unscaled one,
// t → √s t: the weight and each contact's force are unchanged, the damping force too (its
// coefficient goes as √(m k), the velocities as 1/√s). So step k of the scaled run is step k
// of the plain one, up to rounding, and a resting sphere presses with its physical weight.
// Only what moves in physical time (the tool) sees the particles √s times slower.
TEST(DensityScaling, ScalingMapsTheDynamicsOntoThePlainOnesAndKeepsTheWeight) {
  double z_plain = 0, fz_plain = 0;
  for (double s : {1.0, 100.0}) {
    SimConfig c;
    c.particle_particle.surface_energy_j_m2 = 0.0;
    c.particle_particle.pull_off_force_n = 0.0;
    c.particle_container = c.particle_particle;
    c.dt_s = 2e-6 * std::sqrt(s);
    c.gravity_m_s2 = 9.80665 / s;  // as run_on_bed: the weight kept
    Simulation sim(c);
    sim.set_density(2650.0 * s);
    sim.add_particle(0, 0, 2.5e-3, 2.0e-3);
    for (int k = 0; k < 400000; ++k) sim.step();
    const auto& P = sim.particles();
    const double m_phys = 2650.0 * 4.0 / 3.0 * std::numbers::pi * 8e-9;
    const double contact_fz = P.fz[0] + P.m[0] * c.gravity_m_s2;  // the base's push
    EXPECT_NEAR(contact_fz / (m_phys * 9.80665), 1.0, 1e-3) << "scale " << s;
    if (s == 1.0) {
      z_plain = P.z[0];
      fz_plain = contact_fz;
    } else {
      EXPECT_NEAR(P.z[0] / z_plain, 1.0, 1e-12);
      EXPECT_NEAR(contact_fz / fz_plain, 1.0, 1e-9);
    }
  }
}

TEST(DensityScaling, TheReportedInertialNumberIsThatOfTheRunsOwnPeaks) {
  auto p = quick_params();
  p.numerics.density_scale = 4;
  p.numerics.inertial_number_max = 0.5;
  const auto m = testing::small_method(2.0);
  const Bed bed = settle_bed(p, testing::small_specimen(), 3);
  const TwinRun r = run_on_bed(bed, p, m);
  const double d_cone = p.cone.base_diameter_mm * 1e-3, area = std::numbers::pi * 0.25 * d_cone * d_cone;
  const double rho = 4 * bed.particle_density_kg_m3, d = 2 * p.bed.particle_radius_m * (1 - p.bed.radius_spread);
  const double want = m.penetration_speed_mm_min / 60e3 / d_cone * d * std::sqrt(rho / (r.peaks.compressive_n / area));
  EXPECT_NEAR(r.inertial_number_compressive / want, 1.0, 1e-9);
  EXPECT_GT(r.inertial_number_compressive, 0.0);
}

TEST(DensityScaling, AScaledRunPastTheBoundFailsAndAnUnscaledOneOnlyReports) {
  auto p = quick_params();
  p.numerics.inertial_number_max = 1e-9;
  const Bed bed = settle_bed(p, testing::small_specimen(), 3);
  EXPECT_NO_THROW(run_on_bed(bed, p, testing::small_method(2.0)));
  p.numerics.density_scale = 4;
  try {
    run_on_bed(bed, p, testing::small_method(2.0));
    FAIL() << "a scaled run past the bound was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("inertial number"), std::string::npos) << what;
    EXPECT_NE(what.find("numerics.density_scale"), std::string::npos) << what;
  }
}

TEST(DensityScaling, NonsenseScalesAreRefusedNamingTheKey) {
  for (const char* v : {"0.5", "0", "1e5", "nan"}) {
    auto p = quick_params();
    try {
      p.set("numerics.density_scale", v);
      validate(p);
      FAIL() << v << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("numerics.density_scale"), std::string::npos) << e.what();
    }
  }
  auto p = quick_params();
  p.numerics.density_scale = 4;
  p.pore.storage_modulus_pa = 1e6;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace rig::sim
