// The specimen's soil law: Table 10's peaks at 500 mm/min (paper, Table 10), linear in
// water content between its rows, the rate term (three-fold from 50 to 500 mm/min, paper
// §3.1), and the error messages for inputs outside the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "rig/emulate/config.hpp"
#include "rig/emulate/soil_law.hpp"
#include "rig/emulate/soil_specimen.hpp"

namespace re = rig::emulate;

namespace {
// The law a run with --texture/--water gets (EmulatorConfig::resolve_specimen).
re::SoilLawParams law_for(const std::string& texture, double water_pct) {
  re::EmulatorConfig c;
  c.specimen_request.texture = re::table10_texture(texture);
  c.specimen_request.water_pct = water_pct;
  c.resolve_specimen();
  return c.soil;
}
double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// Extremes of a 30 mm penetration at penetration_mm_min and an extraction at 5 mm/min,
// fed to a SoilContact as the emulator does (steps of 1 um).
std::pair<double, double> cycle_extremes(const re::SoilLawParams& p, double penetration_mm_min) {
  re::SoilContact c(p);
  double max_n = -1e9, min_n = 1e9;
  auto visit = [&](double travel, double v) {
    const double f = c.update(travel, v);
    max_n = std::max(max_n, f);
    min_n = std::min(min_n, f);
  };
  const double bottom = p.surface_mm - 30.0;
  for (int k = 0; k <= 40000; ++k) visit(std::max(bottom, -k * 0.001), penetration_mm_min);
  for (int k = 40000; k >= 0; --k) visit(std::max(bottom, -k * 0.001), 5.0);
  return {max_n, min_n};
}
}  // namespace

TEST(SoilSpecimen, CompressivePeakAt500AndFullDepthIsTable10s) {
  // Table 10 (forces_500mm_min.csv): texture, water %, compressive N, adhesive N.
  struct Row {
    const char* texture;
    double water, compressive, adhesive;
  };
  for (const Row& r : {Row{"sandy loam", 20, 74.141, 1.765}, Row{"sandy loam", 10, 47.269, 0.196},
                       Row{"sandy clay loam", 15, 76.691, 0.785}, Row{"loam", 25, 43.347, 2.158}}) {
    const re::SoilLawParams p = law_for(r.texture, r.water);
    EXPECT_LT(rel(re::loading_force_n(p, 30.0, 500.0), r.compressive), 1e-9) << r.texture << " " << r.water;
    EXPECT_LT(rel(re::soil_force_n(p, 30.0, 30.0, 500.0), r.compressive), 1e-9) << r.texture << " " << r.water;
    EXPECT_LT(rel(-re::adhesive_peak_force_n(p, 30.0), r.adhesive), 1e-9) << r.texture << " " << r.water;
    // The whole Fig. 9 cycle: penetration at 500 mm/min, extraction at 5 mm/min.
    const auto [max_n, min_n] = cycle_extremes(p, 500.0);
    EXPECT_LT(rel(max_n, r.compressive), 1e-9) << r.texture << " " << r.water;
    EXPECT_LT(rel(-min_n, r.adhesive), 1e-9) << r.texture << " " << r.water;
  }
}

TEST(SoilSpecimen, InterpolatesLinearlyInWaterContent) {
  const re::SoilSpecimen s = re::table10_specimen("sandy loam", 17.5);
  EXPECT_TRUE(s.interpolated);
  EXPECT_LT(rel(s.compressive_n, (77.279 + 74.141) / 2), 1e-12);
  EXPECT_LT(rel(s.adhesive_n, (1.275 + 1.765) / 2), 1e-12);
  const re::SoilSpecimen q = re::table10_specimen("loam", 11.0);  // a fifth of the way 10 -> 15
  EXPECT_LT(rel(q.compressive_n, 39.228 + 0.2 * (74.337 - 39.228)), 1e-12);
  EXPECT_FALSE(re::table10_specimen("loam", 25.0).interpolated);
}

TEST(SoilSpecimen, TextureIsCaseAndSpaceInsensitive) {
  EXPECT_EQ(re::table10_specimen("  Sandy  CLAY loam ", 20).texture, "sandy clay loam");
  EXPECT_DOUBLE_EQ(re::table10_specimen("LOAM", 20).compressive_n, 72.768);
}

TEST(SoilSpecimen, RateTermIsAThirdAt50AndAdhesionIgnoresTheSpeed) {
  const re::SoilLawParams p = law_for("sandy loam", 20);
  EXPECT_DOUBLE_EQ(p.rate_exponent, re::kPaperRateExponent);
  EXPECT_LT(rel(re::rate_factor(p, 50.0), 1.0 / 3.0), 1e-9);
  EXPECT_EQ(re::rate_factor(p, 500.0), 1.0);
  EXPECT_LT(rel(re::loading_force_n(p, 30.0, 50.0), 74.141 / 3.0), 1e-9);
  const auto [max_50, min_50] = cycle_extremes(p, 50.0);
  const auto [max_500, min_500] = cycle_extremes(p, 500.0);
  EXPECT_LT(rel(max_50, 74.141 / 3.0), 1e-9);
  EXPECT_LT(rel(max_500, 74.141), 1e-9);
  EXPECT_LT(rel(-min_50, 1.765), 1e-9);
  EXPECT_EQ(min_50, min_500);
  // Rate exponent 0: no dependence on the speed at all.
  re::SoilLawParams flat = p;
  flat.rate_exponent = 0.0;
  EXPECT_EQ(re::loading_force_n(flat, 30.0, 50.0), re::loading_force_n(flat, 30.0, 500.0));
}

TEST(SoilSpecimen, UnloadingKeepsThePenetrationSpeedNotTheExtractionSpeed) {
  re::SoilLawParams p = law_for("loam", 15);
  p.surface_mm = 0.0;
  re::SoilContact c(p);
  EXPECT_LT(rel(c.update(-30.0, 500.0), 74.337), 1e-9);
  EXPECT_EQ(c.penetration_speed_mm_min(), 500.0);
  // Reversed at 5 mm/min: halfway down the elastic line of the 500 mm/min peak.
  EXPECT_LT(rel(c.update(-29.85, 5.0), 74.337 / 2), 1e-9);
  EXPECT_EQ(c.penetration_speed_mm_min(), 500.0);
  // Down again at 50 mm/min past the old maximum: the loading law at 50 mm/min.
  EXPECT_LT(rel(c.update(-30.3, 50.0), re::loading_force_n(p, 30.3, 50.0)), 1e-12);
  EXPECT_EQ(c.penetration_speed_mm_min(), 50.0);
}

TEST(SoilSpecimen, ErrorsNameTheInputAndTheAllowedValues) {
  try {
    re::table10_specimen("clay", 20);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'clay'"), std::string::npos) << what;
    EXPECT_NE(what.find("sandy loam, sandy clay loam, loam"), std::string::npos) << what;
  }
  for (double bad : {9.9, 30.0, std::nan("")}) {
    try {
      re::table10_specimen("loam", bad);
      FAIL() << "no exception for " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("10-25 %"), std::string::npos) << what;
      EXPECT_NE(what.find("10, 15, 20, 25"), std::string::npos) << what;
    }
  }
  try {
    re::table10_specimen("loam", 30.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("water content 30 %"), std::string::npos) << e.what();
  }
  re::SoilLawParams p;
  p.rate_exponent = -0.5;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate-exponent"), std::string::npos) << e.what();
  }
}
