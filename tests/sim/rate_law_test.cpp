// The soil's empirical rate law (RateParams, sim/README.md "Rate law"): the power law itself;
// on the compressive resistance (the default), a factor on the push and none on the pull, so
// the adhesion is the rate-independent twin's bit for bit; on the soil's stiffness (the law of
// earlier calibrations), its action on every soil contact (a closed form) in the penetration
// only; and that β = 0 — or the reference strain rate — is the rate-independent twin, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "rig/sim/simulation.hpp"
#include "small_bed.hpp"

namespace rig::sim {
namespace {

using testing::small_method;
using testing::small_params;
using testing::small_specimen;

TEST(RateLaw, FactorIsThePowerLawOfTheConesStrainRateOnWhatTheLawActsOn) {
  RateParams r;
  EXPECT_EQ(r.factor(50, 32), 1.0);  // β = 0: exactly 1 at any speed
  EXPECT_EQ(r.factor(5000, 8), 1.0);
  r.exponent = 0.3;
  EXPECT_EQ(r.factor(500, 32), 1.0);  // at ε̇_ref (500 mm/min, Ø32 mm) exactly 1
  EXPECT_NEAR(r.factor(50, 32), std::pow(0.1, 0.3), 1e-12);
  EXPECT_NEAR(r.factor(250, 16), 1.0, 1e-12);  // the same strain rate on half the cone
  EXPECT_NEAR(r.factor(1000, 32), std::pow(2.0, 0.3), 1e-12);
  EXPECT_EQ(r.acts_on, RateLaw::compressive_resistance);  // the default
  EXPECT_EQ(r.resistance_factor(50, 32), r.factor(50, 32));
  EXPECT_EQ(r.stiffness_factor(50, 32), 1.0);
  r.acts_on = RateLaw::soil_stiffness;
  EXPECT_EQ(r.resistance_factor(50, 32), 1.0);
  EXPECT_EQ(r.stiffness_factor(50, 32), r.factor(50, 32));
}

TEST(RateLaw, ExponentOutsideZeroToOneIsRefusedNamingTheKey) {
  TwinParams p;
  p.rate.exponent = 1.0;
  try {
    validate(p);
    FAIL() << "rate.exponent = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate.exponent"), std::string::npos) << e.what();
  }
  p.rate.exponent = -0.1;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.rate.exponent = 0.5;
  p.rate.reference_strain_rate_per_s = 0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  EXPECT_THROW(p.set("rate.exponnt", "0.2"), std::invalid_argument);  // unknown key
  p.set("rate.exponent", "0.25");
  EXPECT_EQ(p.rate.exponent, 0.25);
  p.rate.reference_strain_rate_per_s = 0.26;
  p.set("rate.acts_on", "soil_stiffness");
  EXPECT_EQ(p.rate.acts_on, RateLaw::soil_stiffness);
  EXPECT_EQ(TwinParams::from_json(p.to_json()).rate.acts_on, RateLaw::soil_stiffness);
  try {
    p.set("rate.acts_on", "stiffnes");
    ADD_FAILURE() << "a misspelt law was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate.acts_on"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("compressive_resistance"), std::string::npos) << e.what();
  }
}

// A sphere resting on the base settles at the Hertz overlap δ = (m g / k1)^(2/3), k1 =
// (4/3) E* √R with E* of the soil at s·G against steel: the factor reaches the wall family.
// Two spheres pressed together with a fixed overlap push with (4/3) E*_pp √R* δ^1.5, E*_pp ∝ G.
TEST(RateLaw, OnTheStiffnessTheFactorActsOnEverySoilContactAsTheClosedFormSays) {
  constexpr double kR = 5e-3, kRho = 2700.0, kG = 1e7;
  SimConfig c;
  c.soil.shear_modulus_pa = kG;
  for (ContactParams* p : {&c.particle_particle, &c.particle_container, &c.particle_tool}) {
    p->model = NormalModel::hertz_mindlin;
    p->restitution = 0.3;
    p->friction = 0;
    p->rolling_friction = 0;
    p->surface_energy_j_m2 = 0;
    p->pull_off_force_n = 0;
  }
  c.dt_s = 0.2 * rayleigh_time_step_s(kR, kRho, 4 * kG, c.soil.poisson);  // the stiffest case
  for (double s : {0.25, 4.0}) {
    SimConfig cc = c;
    cc.gravity_m_s2 = 9.80665;
    Simulation sim(cc);
    sim.set_density(kRho);
    sim.set_soil_stiffness_factor(s);
    sim.add_particle(0, 0, kR + 1e-4, kR);
    for (int k = 0; k < 60000; ++k) sim.step();
    Material soil = c.soil;
    soil.shear_modulus_pa *= s;
    const double k1 = hertz_k1(effective_youngs_pa(soil, c.steel), kR);
    const double delta = std::pow(sim.particles().m[0] * 9.80665 / k1, 2.0 / 3.0);
    EXPECT_NEAR(kR - sim.particles().z[0], delta, 0.005 * delta) << "factor " << s;
  }
  // Pair contact, one force evaluation at a fixed overlap (no gravity, no base).
  // Undamped (e = 1: a damping force would go as √k1) and so heavy that the one step moves
  // nothing: the force at the initial overlap.
  // The factors are set in order before the particles are added ({}: none).
  auto pair_force = [&](std::initializer_list<double> factors) {
    SimConfig cc = c;
    cc.base = false;
    cc.gravity_m_s2 = 0;
    cc.particle_particle.restitution = 1.0;
    Simulation sim(cc);
    sim.set_density(1e18);
    for (double s : factors) sim.set_soil_stiffness_factor(s);
    sim.add_particle(-kR + 5e-5, 0, 0, kR);
    sim.add_particle(kR - 5e-5, 0, 0, kR);
    sim.step();
    return sim.particles().fx[1];
  };
  const double f1 = pair_force({});
  ASSERT_GT(f1, 0.0);
  EXPECT_NEAR(pair_force({3.0}) / f1, 3.0, 1e-9);  // E*_pp = G (1 + ν) / (1 − ν²): linear in G
  // Back to 1: the configured moduli, bit for bit.
  const double back = pair_force({7.0, 1.0});
  EXPECT_EQ(std::memcmp(&back, &f1, sizeof f1), 0);
  Simulation sim(c);
  EXPECT_THROW(sim.set_soil_stiffness_factor(0.0), std::invalid_argument);
}

// The small bed with a short, fast extraction (the speed-up is not what these tests test).
TwinParams quick_replay_params() {
  auto p = small_params();
  p.replay.extraction_speedup = 100;
  p.replay.allow_unvalidated_speedup = true;
  p.replay.extraction_window_mm = 1.0;
  p.replay.end_when_free_mm = 0;
  return p;
}

bool same_curve(const TwinRun& a, const TwinRun& b) {
  if (a.curve.size() != b.curve.size()) return false;
  for (std::size_t i = 0; i < a.curve.size(); ++i)
    if (std::memcmp(&a.curve[i].force_n, &b.curve[i].force_n, sizeof(double)) != 0) return false;
  return true;
}

// At the reference strain rate the law's factor is exactly 1, whatever β: the run is the
// rate-independent twin's, byte for byte. Slower, the factor is in the run's metadata and the
// penetration is exactly that of a soil of G times the factor (with one fixed step for both
// runs: byte for byte up to the end of the penetration); the hold and the extraction are not
// (they run at G).
TEST(RateLaw, OnTheStiffnessAtTheReferenceRateItIsTodaysTwinAndItActsInThePenetrationOnly) {
  const auto p = quick_replay_params();
  const auto spec = small_specimen();
  const Bed bed = settle_bed(p, spec, 5);
  const auto method = small_method(3.0);  // 500 mm/min, Ø12 mm cone
  const TwinRun base = run_on_bed(bed, p, method);

  auto law = p;
  law.rate.exponent = 0.4;
  law.rate.acts_on = RateLaw::soil_stiffness;
  law.rate.reference_strain_rate_per_s = method.penetration_speed_mm_min / 60.0 / p.cone.base_diameter_mm;
  const TwinRun at_ref = run_on_bed(bed, law, method);
  EXPECT_TRUE(same_curve(base, at_ref)) << "the law changed the run at its reference strain rate";
  EXPECT_EQ(at_ref.dt_s, base.dt_s);

  auto slow_method = method;
  slow_method.penetration_speed_mm_min = 50;
  const double factor = std::pow(0.1, 0.4);  // 0.398
  const TwinRun slow_law = run_on_bed(bed, law, slow_method);
  const auto meta = nlohmann::json::parse(slow_law.metadata_json);
  EXPECT_NEAR(meta.at("penetration_stiffness_factor").get<double>(), factor, 1e-12);
  EXPECT_EQ(slow_law.dt_s, base.dt_s);  // a softer soil keeps G's step

  auto fixed = law;
  fixed.numerics.fixed_dt_s = base.dt_s;
  auto softer = p;
  softer.numerics.fixed_dt_s = base.dt_s;
  softer.soil.shear_modulus_pa = p.soil.shear_modulus_pa * fixed.rate.stiffness_factor(50, p.cone.base_diameter_mm);
  const TwinRun a = run_on_bed(bed, fixed, slow_method);
  const TwinRun b = run_on_bed(bed, softer, slow_method);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  std::size_t penetration_points = 0, later_points = 0, later_differ = 0;
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    const bool same = std::memcmp(&a.curve[i].force_n, &b.curve[i].force_n, sizeof(double)) == 0;
    if (a.curve[i].phase == common::Phase::penetration) {
      ++penetration_points;
      ASSERT_TRUE(same) << "penetration point " << i << ": " << a.curve[i].force_n << " vs " << b.curve[i].force_n;
    } else {
      ++later_points;
      later_differ += same ? 0 : 1;
    }
  }
  EXPECT_GT(penetration_points, 10u);
  EXPECT_EQ(a.peaks.compressive_n, b.peaks.compressive_n);
  EXPECT_GT(later_differ * 2, later_points) << "the hold and the extraction ran at the softened G";

  // Faster than the reference, the soil stiffens and the step shortens by √factor.
  auto fast_method = method;
  fast_method.penetration_speed_mm_min = 1000;
  const TwinRun fast_law = run_on_bed(bed, law, fast_method);
  EXPECT_NEAR(fast_law.dt_s, base.dt_s / std::sqrt(std::pow(2.0, 0.4)), 1e-15);
}

// On the compressive resistance (the default): at the reference rate the run is the rate-
// independent twin's byte for byte. Slower, every compressive point of the curve is the
// rate-independent run's at that speed times the factor, and every tensile point is that run's
// own, bit for bit: the bed is the same, so the adhesion peak does not depend on the
// penetration speed through the law. The step stays G's at any speed.
TEST(RateLaw, OnTheResistanceItScalesThePushAndLeavesThePull) {
  const auto p = quick_replay_params();
  const Bed bed = settle_bed(p, small_specimen(), 5);
  const auto method = small_method(3.0);  // 500 mm/min, Ø12 mm cone
  auto law = p;
  law.rate.exponent = 0.4;
  law.rate.reference_strain_rate_per_s = method.penetration_speed_mm_min / 60.0 / p.cone.base_diameter_mm;
  EXPECT_TRUE(same_curve(run_on_bed(bed, p, method), run_on_bed(bed, law, method)))
      << "the law changed the run at its reference strain rate";

  auto slow_method = method;
  slow_method.penetration_speed_mm_min = 50;
  const double factor = std::pow(0.1, 0.4);  // 0.398
  const TwinRun plain = run_on_bed(bed, p, slow_method);
  const TwinRun slow = run_on_bed(bed, law, slow_method);
  const auto meta = nlohmann::json::parse(slow.metadata_json);
  EXPECT_NEAR(meta.at("compressive_resistance_factor").get<double>(), factor, 1e-12);
  EXPECT_FALSE(meta.contains("penetration_stiffness_factor"));
  EXPECT_EQ(slow.dt_s, plain.dt_s);
  ASSERT_EQ(slow.curve.size(), plain.curve.size());
  std::size_t pushed = 0, pulled = 0;
  for (std::size_t i = 0; i < slow.curve.size(); ++i) {
    const double f = plain.curve[i].force_n;
    const double want = f > 0 ? f * factor : f;
    ASSERT_NEAR(slow.curve[i].force_n, want, 1e-12 * std::abs(f)) << "point " << i;
    (f > 0 ? pushed : pulled) += 1;
  }
  EXPECT_GT(pushed, 10u);
  EXPECT_GT(pulled, 10u);
  EXPECT_NEAR(slow.peaks.compressive_n, factor * plain.peaks.compressive_n, 1e-12 * plain.peaks.compressive_n);
  EXPECT_EQ(std::memcmp(&slow.peaks.adhesive_n, &plain.peaks.adhesive_n, sizeof(double)), 0)
      << slow.peaks.adhesive_n << " vs " << plain.peaks.adhesive_n;
  ASSERT_GT(plain.peaks.adhesive_n, 0.0) << "the small bed must pull on the cone for the test to mean anything";
}

}  // namespace
}  // namespace rig::sim
