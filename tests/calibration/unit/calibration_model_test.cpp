// The stored calibration record: JSON round trip, mapping, fit figures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "rig/calibration/calibration_model.hpp"
#include "rig/calibration/twin_params.hpp"

using namespace rig::calibration;

namespace {

Calibration sample() {
  Calibration c;
  c.name = "t";
  c.seeds = 10;
  c.extraction_speedup = 30;
  c.applies_to = rig::calibration::ApplyTo::soil;
  const double w[] = {10, 15, 20, 25}, dg[] = {0.1, 0.2, 0.4, 0.4}, f0[] = {-0.02, -0.05, -0.09, -0.07},
               a[] = {0.196, 1.275, 1.765, 1.471}, s[] = {0.2, 1.25, 1.8, 1.5};
  for (int i = 0; i < 4; ++i) {
    CalibratedCondition k;
    k.texture = "sandy loam";
    k.water_content_pct = w[i];
    k.surface_energy_j_m2 = dg[i];
    k.pull_off_force_n = f0[i];
    k.adhesive_exp_n = a[i];
    k.adhesive_sim_mean_n = s[i];
    k.compressive_exp_n = 50;
    k.compressive_sim_mean_n = 40 + i;
    k.run_ids = {1 + i, 5 + i};
    k.rel_error = (s[i] - a[i]) / a[i];
    c.conditions.push_back(k);
  }
  finish(c);
  return c;
}

}  // namespace

TEST(CalibrationModel, MappingInterpolatesLinearlyAndClampsOutside) {
  const auto c = sample();
  const auto p = c.at("Sandy Loam", 17.5);  // halfway between 15 and 20
  EXPECT_NEAR(p.surface_energy_j_m2, 0.3, 1e-12);
  EXPECT_NEAR(p.pull_off_force_n, -0.07, 1e-12);
  EXPECT_FALSE(p.clamped);
  const auto q = c.at("sandy loam", 30);
  EXPECT_TRUE(q.clamped);
  EXPECT_DOUBLE_EQ(q.surface_energy_j_m2, 0.4);
  EXPECT_DOUBLE_EQ(c.at("sandy loam", 10).pull_off_force_n, -0.02);
  try {
    c.at("clay", 20);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sandy loam"), std::string::npos) << e.what();
  }
}

TEST(CalibrationModel, FitFiguresAreThoseOfTheConditions) {
  const auto c = sample();
  // errors 0.004, -0.025, 0.035, 0.029 -> RMSE = sqrt((16+625+1225+841)e-6 / 4) = 0.0260048
  EXPECT_NEAR(c.adhesion_fit.rmse, std::sqrt((16e-6 + 625e-6 + 1225e-6 + 841e-6) / 4), 1e-9);
  EXPECT_EQ(c.adhesion_fit.n, 4u);
  ASSERT_EQ(c.mapping.size(), 1u);
  ASSERT_TRUE(c.mapping[0].surface_energy_quadratic.has_value());
}

TEST(CalibrationModel, JsonRoundTrip) {
  auto c = sample();
  c.failed_runs = 3;
  c.conditions[1].failed_runs = 2;
  const auto d = calibration_from_json(to_json(c));
  EXPECT_EQ(d.failed_runs, 3u);
  EXPECT_EQ(d.conditions[1].failed_runs, 2u);
  EXPECT_EQ(d.conditions[0].failed_runs, 0u);
  EXPECT_EQ(d.name, "t");
  EXPECT_EQ(d.seeds, 10u);
  EXPECT_DOUBLE_EQ(d.extraction_speedup, 30);
  EXPECT_EQ(d.applies_to, rig::calibration::ApplyTo::soil);
  ASSERT_EQ(d.conditions.size(), 4u);
  EXPECT_DOUBLE_EQ(d.conditions[2].pull_off_force_n, -0.09);
  EXPECT_EQ(d.conditions[3].run_ids, (std::vector<long long>{4, 8}));
  EXPECT_NEAR(d.adhesion_fit.r2, c.adhesion_fit.r2, 1e-12);
  EXPECT_NEAR(d.at("sandy loam", 12.5).surface_energy_j_m2, 0.15, 1e-12);
  EXPECT_THROW(calibration_from_json("not json"), std::runtime_error);
  EXPECT_THROW(calibration_from_json("{\"conditions\":[{\"texture\":\"x\"}]}"), std::runtime_error);
}

// What the calibration chose among the measured series is stored with it; older records
// have no notes.
TEST(CalibrationModel, NotesAreStoredAndOlderRecordsHaveNone) {
  auto c = sample();
  c.notes = {"sandy loam 10 % at 500 mm/min has 2 series: took trials 1,2 (paper-500 v1, ...); left out trial 3 (...)"};
  const std::string j = to_json(c);
  EXPECT_EQ(calibration_from_json(j).notes, c.notes);
  const std::string key = "\"notes\"";
  const auto at = j.find(key);
  ASSERT_NE(at, std::string::npos);
  // A record without the key (renamed to one the reader does not know) loads with none.
  EXPECT_TRUE(calibration_from_json(std::string(j).replace(at, key.size(), "\"older_key\"")).notes.empty());
}

// The record keeps the strings stored calibrations have ("soil", "tool").
TEST(CalibrationModel, ContactsAreStoredAsTheirNames) {
  Calibration c = sample();
  c.applies_to = ApplyTo::tool;
  const std::string j = to_json(c);
  EXPECT_NE(j.find("\"applies_to\": \"tool\""), std::string::npos) << j.substr(0, 400);
  EXPECT_EQ(calibration_from_json(j).applies_to, ApplyTo::tool);
  const std::string key = "\"applies_to\": \"tool\",";
  const auto at = j.find(key);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(calibration_from_json(std::string(j).erase(at, key.size())).applies_to, ApplyTo::soil);  // older records
  EXPECT_THROW(calibration_from_json(std::string(j).replace(at, key.size(), "\"applies_to\": \"both\",")),
               std::runtime_error);
}

// A calibration that fits compression carries the bed's stiffness G per condition; the
// mapping interpolates it like Δγ and f0, and replays give it to the soil (every contact of
// a particle), the calibrated Δγ and f0 to the contacts they belong to.
TEST(CalibrationModel, BedStiffnessIsStoredMappedAndAppliedToTheSoil) {
  Calibration c = sample();
  c.fits_compression = true;
  c.bed_shear_modulus_min_pa = 3e5;
  c.bed_shear_modulus_max_pa = 3e7;
  const double g[] = {2e6, 4e6, 3e6, 1e6};
  for (int i = 0; i < 4; ++i) {
    c.conditions[i].bed_shear_modulus_pa = g[i];
    c.conditions[i].compression_evaluations = 2;
    c.conditions[i].compression_note = "tolerance";
  }
  finish(c);
  const auto d = calibration_from_json(to_json(c));
  EXPECT_TRUE(d.fits_compression);
  EXPECT_DOUBLE_EQ(d.bed_shear_modulus_min_pa, 3e5);
  EXPECT_DOUBLE_EQ(d.bed_shear_modulus_max_pa, 3e7);
  ASSERT_TRUE(d.conditions[1].bed_shear_modulus_pa.has_value());
  EXPECT_DOUBLE_EQ(*d.conditions[1].bed_shear_modulus_pa, 4e6);
  EXPECT_EQ(d.conditions[2].compression_evaluations, 2);
  EXPECT_EQ(d.conditions[2].compression_note, "tolerance");
  const auto p = d.at("sandy loam", 17.5);  // halfway between 15 % (4 MPa) and 20 % (3 MPa)
  ASSERT_TRUE(p.bed_shear_modulus_pa.has_value());
  EXPECT_NEAR(*p.bed_shear_modulus_pa, 3.5e6, 1e-6);
  EXPECT_FALSE(p.bed_pull_off_force_n.has_value());

  for (ApplyTo where : {ApplyTo::soil, ApplyTo::tool}) {
    TwinOptions o;
    o.apply_to = where;
    const auto params = twin_params_for("sandy loam", o, p);
    EXPECT_NEAR(params.soil.shear_modulus_pa, 3.5e6, 1e-6);
    EXPECT_NEAR(params.particle_tool.pull_off_force_n, p.pull_off_force_n, 1e-12);
    const auto base = twin_params_for("sandy loam", o);
    EXPECT_DOUBLE_EQ(params.steel.shear_modulus_pa, base.steel.shear_modulus_pa);
    if (where == ApplyTo::tool)
      EXPECT_DOUBLE_EQ(params.particle_particle.pull_off_force_n, base.particle_particle.pull_off_force_n);
    else
      EXPECT_NEAR(params.particle_particle.pull_off_force_n, p.pull_off_force_n, 1e-12);
  }
  // A record without the fit: replays keep the set's stiffness.
  const auto plain = calibration_from_json(to_json(sample()));
  EXPECT_FALSE(plain.at("sandy loam", 15).bed_shear_modulus_pa.has_value());
}

// A calibration made with the earlier bed-cohesion fit carries the bed's f0_pp per
// condition; its record still loads, the mapping interpolates it like the tool's values, and
// replays put it on the soil's contacts only.
TEST(CalibrationModel, EarlierBedCohesionRecordsStillLoadAndApplyToTheSoilContactsOnly) {
  Calibration c = sample();
  c.applies_to = ApplyTo::tool;
  c.fits_compression = true;
  c.bed_pull_off_min_n = -20;
  c.bed_pull_off_max_n = -0.01;
  const double bed[] = {-9.0, -16.0, -15.0, -10.0};
  for (int i = 0; i < 4; ++i) {
    c.conditions[i].bed_pull_off_force_n = bed[i];
    c.conditions[i].compressive_rel_error = 0.01 * i;
  }
  finish(c);
  // Written with the earlier key names of the search's count.
  std::string text = to_json(c);
  const std::string now_key = "\"compression_evaluations\": 0";
  for (std::size_t at; (at = text.find(now_key)) != std::string::npos;)
    text.replace(at, now_key.size(), "\"cohesion_evaluations\": 3");
  const auto d = calibration_from_json(text);
  EXPECT_TRUE(d.fits_compression);
  EXPECT_DOUBLE_EQ(d.bed_pull_off_min_n, -20);
  ASSERT_TRUE(d.conditions[1].bed_pull_off_force_n.has_value());
  EXPECT_DOUBLE_EQ(*d.conditions[1].bed_pull_off_force_n, -16.0);
  EXPECT_DOUBLE_EQ(d.conditions[3].compressive_rel_error, 0.03);
  EXPECT_EQ(d.conditions[2].compression_evaluations, 3);
  const auto p = d.at("sandy loam", 17.5);
  ASSERT_TRUE(p.bed_pull_off_force_n.has_value());
  EXPECT_NEAR(*p.bed_pull_off_force_n, -15.5, 1e-12);

  TwinOptions o;
  o.apply_to = ApplyTo::tool;
  const auto params = twin_params_for("sandy loam", o, p);
  EXPECT_NEAR(params.particle_particle.pull_off_force_n, -15.5, 1e-12);
  EXPECT_NEAR(params.particle_tool.pull_off_force_n, -0.07, 1e-12);
  const auto base = twin_params_for("sandy loam", o);
  EXPECT_DOUBLE_EQ(params.particle_container.pull_off_force_n, base.particle_container.pull_off_force_n);
  EXPECT_DOUBLE_EQ(params.particle_particle.surface_energy_j_m2, base.particle_particle.surface_energy_j_m2);
  o.apply_to = ApplyTo::soil;  // would overwrite the bed's f0 with the tool's: refused
  EXPECT_THROW(twin_params_for("sandy loam", o, p), std::invalid_argument);

  // A record of an adhesion-only calibration has no bed cohesion: replays keep the set's.
  const auto old = calibration_from_json(to_json(sample()));
  EXPECT_FALSE(old.fits_compression);
  EXPECT_FALSE(old.at("sandy loam", 15).bed_pull_off_force_n.has_value());
}

// A calibration at two speeds stores β per condition with its interval, the speeds and
// sources, maps β in water content, pools it per texture, and puts it into the twin.
TEST(CalibrationModel, RateLawIsStoredMappedPooledAndAppliedToTheTwin) {
  Calibration c = sample();
  c.penetration_speed_mm_min = 500;
  c.speeds_mm_min = {50, 500};
  c.rate_reference_strain_rate_per_s = 500.0 / 60.0 / 32.0;
  const double beta[] = {0.1, 0.3, 0.4, 0.6};
  for (int i = 0; i < 4; ++i) {
    CalibratedCondition::Rate r;
    r.exponent = beta[i];
    r.se = 0.05;
    r.ci_low = beta[i] - 0.1;
    r.ci_high = beta[i] + 0.1;
    r.raw_exponent = beta[i];
    r.speeds_mm_min = {500, 50};
    r.shear_modulus_pa = {2e6, 2e6 * std::pow(0.1, beta[i])};
    r.compressive_exp_n = {50, 30};
    r.compressive_sim_mean_n = {51, 29};
    r.compressive_sim_se_n = {3, 2};
    r.adhesive_exp_n = {1.2, 1.1};
    r.sources = {"paper Table 10", "paper Table 11"};
    c.conditions[static_cast<std::size_t>(i)].rate = r;
    c.conditions[static_cast<std::size_t>(i)].source = "paper Table 10";
  }
  finish(c);
  const Calibration back = calibration_from_json(to_json(c));
  ASSERT_EQ(back.speeds_mm_min, (std::vector<double>{50, 500}));
  EXPECT_DOUBLE_EQ(back.min_speed_mm_min(), 50);
  EXPECT_DOUBLE_EQ(back.max_speed_mm_min(), 500);
  ASSERT_TRUE(back.conditions[1].rate);
  EXPECT_DOUBLE_EQ(back.conditions[1].rate->exponent, 0.3);
  EXPECT_DOUBLE_EQ(back.conditions[1].rate->ci_high, 0.4);
  EXPECT_EQ(back.conditions[1].rate->sources[1], "paper Table 11");
  EXPECT_TRUE(back.used_series("sandy loam", 15, 50, "paper Table 11"));
  EXPECT_FALSE(back.used_series("sandy loam", 15, 50, "held-out.csv"));
  EXPECT_FALSE(back.used_series("sandy loam", 15, 250, "paper Table 11"));
  EXPECT_TRUE(back.used_series("sandy loam", 15, 500, "paper Table 10"));
  // β mapped piecewise-linearly in water content, with the reference strain rate.
  const ToolParameters t = back.at("sandy loam", 17.5);
  ASSERT_TRUE(t.rate_exponent);
  EXPECT_NEAR(*t.rate_exponent, 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(t.rate_reference_strain_rate_per_s, 500.0 / 60.0 / 32.0);
  // Pooled per texture: equal SEs, so the mean of the four (0.35), random effects (τ > 0).
  const TextureMapping* m = back.mapping_for("sandy loam");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->pooled_rate_conditions, 4u);
  EXPECT_NEAR(m->pooled_rate_exponent, 0.35, 1e-12);
  EXPECT_GT(m->pooled_rate_between_sd, 0.1);
  // Into the twin: rate.exponent and the reference strain rate.
  const auto p = twin_params_for("sandy loam", TwinOptions{}, t);
  EXPECT_NEAR(p.rate.exponent, 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(p.rate.reference_strain_rate_per_s, 500.0 / 60.0 / 32.0);
  // On the compressive resistance, stored as such; a record without the key is one of the
  // stiffness law (the only one before the choice was stored) and replays as it was fitted.
  EXPECT_EQ(p.rate.acts_on, rig::sim::RateLaw::compressive_resistance);
  auto j = nlohmann::json::parse(to_json(c));
  EXPECT_EQ(j.at("rate_acts_on"), "compressive_resistance");
  j.erase("rate_acts_on");
  const Calibration older = calibration_from_json(j.dump());
  EXPECT_EQ(older.rate_acts_on, rig::sim::RateLaw::soil_stiffness);
  EXPECT_EQ(twin_params_for("sandy loam", TwinOptions{}, older.at("sandy loam", 17.5)).rate.acts_on,
            rig::sim::RateLaw::soil_stiffness);
  j["rate_acts_on"] = "viscosity";
  try {
    (void)calibration_from_json(j.dump());
    ADD_FAILURE() << "an unknown law was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rate_acts_on"), std::string::npos) << e.what();
  }
  // A one-speed calibration: no β anywhere, the twin rate-independent.
  const Calibration one = calibration_from_json(to_json(sample()));
  EXPECT_FALSE(one.at("sandy loam", 15).rate_exponent);
  EXPECT_EQ(twin_params_for("sandy loam", TwinOptions{}, one.at("sandy loam", 15)).rate.exponent, 0.0);
}
