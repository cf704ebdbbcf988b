#include <gtest/gtest.h>

#include "rig/sim/params.hpp"

namespace rig::sim {
namespace {

TEST(Params, NamedSetsAreTables6And7) {
  const auto sl = TwinParams::named("sandy-loam");
  EXPECT_DOUBLE_EQ(sl.particle_particle.friction, 0.81);
  EXPECT_DOUBLE_EQ(sl.particle_tool.friction, 0.85);
  EXPECT_DOUBLE_EQ(sl.particle_particle.rolling_friction, 0.29);
  EXPECT_DOUBLE_EQ(sl.particle_tool.rolling_friction, 0.23);
  EXPECT_DOUBLE_EQ(sl.particle_particle.restitution, 0.45);
  EXPECT_DOUBLE_EQ(sl.particle_tool.restitution, 0.35);
  const auto co = TwinParams::named("cohesive");
  EXPECT_DOUBLE_EQ(co.particle_particle.friction, 0.36);
  EXPECT_DOUBLE_EQ(co.particle_tool.friction, 0.24);
  EXPECT_DOUBLE_EQ(co.particle_particle.rolling_friction, 0.18);
  EXPECT_DOUBLE_EQ(co.particle_tool.rolling_friction, 0.12);
  EXPECT_DOUBLE_EQ(co.particle_particle.restitution, 0.30);
  EXPECT_DOUBLE_EQ(co.particle_tool.restitution, 0.40);
  for (const auto& p : {sl, co}) {
    EXPECT_DOUBLE_EQ(p.particle_particle.plasticity_ratio, 0.75);  // Table 5
    EXPECT_DOUBLE_EQ(p.particle_particle.tensile_exponent, 5.0);
    EXPECT_DOUBLE_EQ(p.particle_particle.slope_exponent, 1.5);
    EXPECT_NEAR(p.particle_particle.tangential_stiffness_multiplier, 0.28571, 1e-5);
    EXPECT_DOUBLE_EQ(p.soil.poisson, 0.32);
    EXPECT_DOUBLE_EQ(p.steel.poisson, 0.30);
    EXPECT_NO_THROW(validate(p));
  }
  EXPECT_THROW(TwinParams::named("clay"), std::invalid_argument);
}

TEST(Params, JsonAndTomlRoundTrip) {
  auto p = TwinParams::named("cohesive");
  p.particle_tool.surface_energy_j_m2 = 0.42;
  p.bed.particle_count = 123;
  p.particle_particle.model = NormalModel::hertz_mindlin;
  p.particle_particle.surface_energy_j_m2 = 0;
  p.particle_particle.pull_off_force_n = 0;
  EXPECT_EQ(TwinParams::from_json(p.to_json()).to_json(), p.to_json());
  EXPECT_EQ(TwinParams::from_toml(p.to_toml()).to_json(), p.to_json());
}

TEST(Params, OverlaysStartFromABaseSetAndSetWorks) {
  const auto p = TwinParams::from_toml("base = \"cohesive\"\n[particle_tool]\nsurface_energy_j_m2 = 0.7\n");
  EXPECT_DOUBLE_EQ(p.particle_tool.surface_energy_j_m2, 0.7);
  EXPECT_DOUBLE_EQ(p.particle_tool.friction, 0.24);
  auto q = TwinParams::named("sandy-loam");
  q.set("particle_tool.pull_off_force_n", "-0.08");
  q.set("particle_tool.damping", "viscous_only");
  EXPECT_EQ(q.particle_tool.rolling_model, RollingModel::elastic_plastic);  // the default (sim/README.md)
  q.set("particle_particle.rolling_model", "constant_torque");
  EXPECT_DOUBLE_EQ(q.particle_tool.pull_off_force_n, -0.08);
  EXPECT_EQ(q.particle_tool.damping, DampingMode::viscous_only);
  EXPECT_EQ(q.particle_particle.rolling_model, RollingModel::constant_torque);
  EXPECT_EQ(q.particle_tool.rolling_model, RollingModel::elastic_plastic);
  EXPECT_EQ(TwinParams::from_toml(q.to_toml()).particle_particle.rolling_model, RollingModel::constant_torque);
}

void expect_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Params, ErrorsNameTheKeyOrLine) {
  expect_error([] { TwinParams::from_json(R"({"particle_tool": {"plasticity_ratio": 1.0}})"); },
               "particle_tool.plasticity_ratio");
  expect_error([] { TwinParams::from_json(R"({"particle_tool": {"surface_energy_j_m2": -1}})"); },
               "particle_tool.surface_energy_j_m2");
  expect_error([] { TwinParams::from_json(R"({"particle_tool": {"surfce_energy": 1}})"); },
               "particle_tool.surfce_energy");
  expect_error([] { TwinParams::from_json(R"({"bed": {"particle_count": "many"}})"); }, "bed.particle_count");
  expect_error([] { TwinParams::from_json(R"({"nonsense": {}})"); }, "nonsense");
  expect_error([] { TwinParams::from_json(R"({"particle_particle": {"rolling_model": "spring"}})"); },
               "particle_particle.rolling_model");
  expect_error([] { TwinParams::from_toml("[soil]\nshear_modulus_pa = = 3\n"); }, "line 2");
  expect_error([] { TwinParams::from_json(R"({"numerics": {"rayleigh_fraction": 2}})"); }, "numerics.rayleigh_fraction");
  expect_error([] { TwinParams::from_json(R"({"particle_particle": {"model": "jkr"}})"); }, "particle_particle.model");
}

TEST(Params, ExtractionSpeedUpOnlyWhereItIsQuasiStatic) {
  // Up to x10 with the elastic-plastic rolling on every family (the default): accepted.
  EXPECT_NO_THROW(TwinParams::from_json(R"({"replay": {"extraction_speedup": 10}})"));
  // Beyond it, or with the constant torque on any family: refused unless allowed.
  expect_error([] { TwinParams::from_json(R"({"replay": {"extraction_speedup": 10.5}})"); }, "replay.extraction_speedup");
  expect_error([] {
    TwinParams::from_json(R"({"replay": {"extraction_speedup": 2}, "particle_tool": {"rolling_model": "constant_torque"}})");
  }, "replay.extraction_speedup");
  EXPECT_NO_THROW(TwinParams::from_json(R"({"replay": {"extraction_speedup": 50, "allow_unvalidated_speedup": true}})"));
  // The speed-up was measured on the rate-independent law: not with the viscous overstress.
  expect_error([] {
    TwinParams::from_json(R"({"replay": {"extraction_speedup": 2}, "particle_container": {"overstress_ratio": 1}})");
  }, "overstress_ratio = 0");
  // The message names the validated factor itself.
  expect_error([] { TwinParams::from_json(R"({"replay": {"extraction_speedup": 11}})"); }, "up to x10 ");
}

TEST(Params, RayleighStepOfTheBenchmarkReference) {
  // G = 1e7 Pa, ρ ≈ 2700 kg/m³, R = 5 mm, ν = 0.32: 20 % of the Rayleigh step is the
  // 5.56e-5 s of the LIGGGHTS 3.8.0 reference run (bench_sim's reference bed).
  EXPECT_NEAR(0.2 * rayleigh_time_step_s(5e-3, 2702, 1e7, 0.32), 5.56e-5, 0.01e-5);
}

}  // namespace
}  // namespace rig::sim

namespace rig::sim {
namespace {
TEST(Params, AssignTakesOneKeyEqualsValueAndRefusesOtherText) {
  auto p = TwinParams::named("cohesive");
  p.assign("particle_tool.surface_energy_j_m2=0.4");
  EXPECT_DOUBLE_EQ(p.particle_tool.surface_energy_j_m2, 0.4);
  try {
    p.assign("particle_tool.surface_energy_j_m2");
    FAIL() << "text without '=' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected key=value"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace rig::sim
