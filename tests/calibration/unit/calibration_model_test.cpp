// The stored calibration record: JSON round trip, mapping, fit figures.
#include <gtest/gtest.h>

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
