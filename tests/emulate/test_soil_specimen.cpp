// The specimen's soil law: Table 10's peaks at 500 mm/min and Table 11's at 50 mm/min
// (paper §3.1), linear in water content between their rows, a power law in the speed
// through both tables (the adhesion linear in log speed), and the error messages for
// inputs outside the tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rig/common/reference.hpp"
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

// Table 10 as rig::common ships it (forces_500mm_min.csv): the twelve conditions.
const std::vector<rig::common::ForceRow>& table10_rows() {
  static const auto rows = rig::common::parse_force_table(rig::common::reference_csv("forces_500mm_min.csv"), "Table 10");
  return rows;
}
// Table 11 (forces_50mm_min.csv): the same conditions at 50 mm/min, in the same order.
const std::vector<rig::common::ForceRow>& table11_rows() {
  static const auto rows = rig::common::parse_force_table(rig::common::reference_csv("forces_50mm_min.csv"), "Table 11");
  return rows;
}

TEST(SoilSpecimen, CompressivePeakAt500AndFullDepthIsTable10s) {
  // Every condition of Table 10, with the replicate scatter off: the law's peaks are the
  // table's to 1e-9 (relative); the cycle is the whole Fig. 9 curve, penetration at
  // 500 mm/min, extraction at 5 mm/min.
  ASSERT_EQ(table10_rows().size(), 12u);
  for (const auto& r : table10_rows()) {
    re::SoilLawParams p = law_for(r.texture, r.water_content_pct);
    p.replicate_sd_pct = 0.0;
    const std::string what = r.texture + " " + std::to_string(r.water_content_pct);
    EXPECT_LT(rel(re::loading_force_n(p, 30.0, 500.0), r.compressive_n), 1e-9) << what;
    EXPECT_LT(rel(re::soil_force_n(p, 30.0, 30.0, 500.0), r.compressive_n), 1e-9) << what;
    EXPECT_LT(rel(-re::adhesive_peak_force_n(p, 30.0, 500.0), r.adhesive_n), 1e-9) << what;
    const auto [max_n, min_n] = cycle_extremes(p, 500.0);
    EXPECT_LT(rel(max_n, r.compressive_n), 1e-9) << what;
    EXPECT_LT(rel(-min_n, r.adhesive_n), 1e-9) << what;
  }
}

TEST(SoilSpecimen, PeaksAt50MmMinAreTable11s) {
  // Every condition penetrated at 50 mm/min (extraction 5 mm/min): the compressive and the
  // adhesive peaks are Table 11's, to 1e-9, from the pure law and from a whole cycle.
  ASSERT_EQ(table11_rows().size(), 12u);
  for (const auto& r : table11_rows()) {
    re::SoilLawParams p = law_for(r.texture, r.water_content_pct);
    p.replicate_sd_pct = 0.0;
    const std::string what = r.texture + " " + std::to_string(r.water_content_pct);
    EXPECT_LT(rel(re::loading_force_n(p, 30.0, 50.0), r.compressive_n), 1e-9) << what;
    EXPECT_LT(rel(-re::adhesive_peak_force_n(p, 30.0, 50.0), r.adhesive_n), 1e-9) << what;
    const auto [max_n, min_n] = cycle_extremes(p, 50.0);
    EXPECT_LT(rel(max_n, r.compressive_n), 1e-9) << what;
    EXPECT_LT(rel(-min_n, r.adhesive_n), 1e-9) << what;
  }
}

TEST(SoilSpecimen, At250MmMinThePowerLawThroughBothTables) {
  // Between the tables: F_c(v) = F_500 (v / 500)^b, b = ln(F_500 / F_50) / ln 10, per
  // condition, so strictly between Table 11 and Table 10; the adhesion linear in log10 v.
  for (std::size_t i = 0; i < table10_rows().size(); ++i) {
    const auto& fast = table10_rows()[i];
    const auto& slow = table11_rows()[i];
    ASSERT_EQ(fast.texture, slow.texture);
    ASSERT_EQ(fast.water_content_pct, slow.water_content_pct);
    re::SoilLawParams p = law_for(fast.texture, fast.water_content_pct);
    p.replicate_sd_pct = 0.0;
    const std::string what = fast.texture + " " + std::to_string(fast.water_content_pct);
    const double b = std::log(fast.compressive_n / slow.compressive_n) / std::log(10.0);
    EXPECT_NEAR(p.rate_exponent, b, 1e-12) << what;
    const double f250 = re::loading_force_n(p, 30.0, 250.0);
    EXPECT_LT(rel(f250, fast.compressive_n * std::pow(0.5, b)), 1e-12) << what;
    EXPECT_GT(f250, slow.compressive_n) << what;
    EXPECT_LT(f250, fast.compressive_n) << what;
    const double a250 = fast.adhesive_n + (fast.adhesive_n - slow.adhesive_n) * std::log10(0.5);
    EXPECT_LT(rel(-re::adhesive_peak_force_n(p, 30.0, 250.0), a250), 1e-12) << what;
  }
  // Outside 50-500 mm/min the same power law: e.g. 5 mm/min, a decade below Table 11.
  re::SoilLawParams p = law_for("loam", 20);
  p.replicate_sd_pct = 0.0;
  EXPECT_LT(rel(re::loading_force_n(p, 30.0, 5.0), 27.852 * (27.852 / 72.768)), 1e-12);
}

TEST(SoilSpecimen, ReplicatePeaksScatterAroundTable10WithTheDocumentedSd) {
  // A specimen's law has the 5 % replicate SD by default; each penetration's peaks are the
  // table's times that penetration's factors, exactly.
  const auto& row = table10_rows()[2];
  const re::SoilLawParams p = law_for(row.texture, row.water_content_pct);
  EXPECT_DOUBLE_EQ(p.replicate_sd_pct, re::kSpecimenReplicateSdPct);
  re::SoilContact c(p, /*seed=*/7);
  for (std::uint64_t k = 0; k < 3; ++k) {
    double max_n = -1e9, min_n = 1e9;
    for (int i = 0; i <= 400; ++i) max_n = std::max(max_n, c.update(p.surface_mm - 0.1 * std::min(i, 300), 500.0));
    for (int i = 300; i >= -10; --i) min_n = std::min(min_n, c.update(p.surface_mm - 0.1 * i, 5.0));
    const auto f = re::replicate_factors(7, k, re::kSpecimenReplicateSdPct);
    EXPECT_EQ(c.penetrations(), k + 1);
    EXPECT_LT(rel(max_n, row.compressive_n * f.compressive), 1e-9) << k;
    EXPECT_LT(rel(-min_n, row.adhesive_n * f.adhesive), 1e-9) << k;
    EXPECT_NE(f.compressive, 1.0);
  }
}

TEST(SoilSpecimen, InterpolatesLinearlyInWaterContent) {
  const re::SoilSpecimen s = re::table10_specimen("sandy loam", 17.5);
  EXPECT_TRUE(s.interpolated);
  EXPECT_LT(rel(s.compressive_n, (77.279 + 74.141) / 2), 1e-12);
  EXPECT_LT(rel(s.adhesive_n, (1.275 + 1.765) / 2), 1e-12);
  EXPECT_LT(rel(s.compressive_50_n, (49.329 + 45.112) / 2), 1e-12);  // Table 11, likewise
  EXPECT_LT(rel(s.adhesive_50_n, (1.138 + 1.785) / 2), 1e-12);
  // The law through the interpolated values plays them at both speeds.
  re::SoilLawParams p = law_for("sandy loam", 17.5);
  EXPECT_LT(rel(re::loading_force_n(p, 30.0, 50.0), s.compressive_50_n), 1e-9);
  EXPECT_LT(rel(re::adhesive_force_at_speed_n(p, 50.0), s.adhesive_50_n), 1e-9);
  const re::SoilSpecimen q = re::table10_specimen("loam", 11.0);  // a fifth of the way 10 -> 15
  EXPECT_LT(rel(q.compressive_n, 39.228 + 0.2 * (74.337 - 39.228)), 1e-12);
  EXPECT_FALSE(re::table10_specimen("loam", 25.0).interpolated);
}

TEST(SoilSpecimen, TextureIsCaseAndSpaceInsensitive) {
  EXPECT_EQ(re::table10_specimen("  Sandy  CLAY loam ", 20).texture, "sandy clay loam");
  EXPECT_DOUBLE_EQ(re::table10_specimen("LOAM", 20).compressive_n, 72.768);
}

TEST(SoilSpecimen, RateTermsFollowThePenetrationSpeedAndZeroTurnsThemOff) {
  re::SoilLawParams p = law_for("sandy loam", 20);
  p.replicate_sd_pct = 0.0;
  EXPECT_EQ(re::rate_factor(p, 500.0), 1.0);
  EXPECT_LT(rel(re::rate_factor(p, 50.0), 45.112 / 74.141), 1e-9);  // Table 11 / Table 10
  EXPECT_LT(rel(re::adhesive_force_at_speed_n(p, 50.0), 1.785), 1e-9);
  EXPECT_EQ(re::adhesive_force_at_speed_n(p, 500.0), 1.765);
  // The extraction speed does not matter: a cycle at 500 mm/min pulled out at 5 mm/min
  // keeps Table 10's adhesion.
  const auto [max_500, min_500] = cycle_extremes(p, 500.0);
  EXPECT_LT(rel(-min_500, 1.765), 1e-9);
  // Rate terms 0: no dependence on the speed at all.
  re::SoilLawParams flat = p;
  flat.rate_exponent = 0.0;
  flat.adhesion_rate_per_decade = 0.0;
  EXPECT_EQ(re::loading_force_n(flat, 30.0, 50.0), re::loading_force_n(flat, 30.0, 500.0));
  EXPECT_EQ(re::adhesive_peak_force_n(flat, 30.0, 50.0), re::adhesive_peak_force_n(flat, 30.0, 500.0));
  // The adhesion never turns compressive: a steep rate far below 500 mm/min gives 0.
  re::SoilLawParams steep = p;
  steep.adhesion_rate_per_decade = 1.0;
  EXPECT_EQ(re::adhesive_force_at_speed_n(steep, 0.5), 0.0);
}

TEST(SoilSpecimen, UnloadingKeepsThePenetrationSpeedNotTheExtractionSpeed) {
  re::SoilLawParams p = law_for("loam", 15);
  p.replicate_sd_pct = 0.0;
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
