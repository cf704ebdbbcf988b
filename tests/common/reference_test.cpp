// The shipped reference tables: embedded, parsed, and consistent with the paper.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rig/common/specimen.hpp"
#include "rig/common/reference.hpp"

using namespace rig::common;

TEST(Reference, Table10IsEmbeddedAndParses) {
  const auto rows = parse_force_table(reference_csv("forces_500mm_min.csv"), "forces_500mm_min.csv");
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0].texture, "sandy loam");
  EXPECT_DOUBLE_EQ(rows[0].compressive_n, 47.269);
  // Table 10 (not Table 13) for sandy clay loam 20 / 25 %: 1.765 / 1.961 N.
  EXPECT_DOUBLE_EQ(rows[6].adhesive_n, 1.765);
  EXPECT_DOUBLE_EQ(rows[7].adhesive_n, 1.961);
  for (const auto& r : rows) {
    EXPECT_DOUBLE_EQ(r.penetration_speed_mm_min, 500.0);
    EXPECT_DOUBLE_EQ(r.extraction_speed_mm_min, 5.0);
    EXPECT_LT(r.adhesive_sd_n, 0.0);  // not given by the paper
  }
}

TEST(Reference, SpecimensJoinTables1And8AndValidate) {
  const auto s = reference_specimens();
  ASSERT_EQ(s.size(), 12u);
  for (const auto& sp : s) EXPECT_NO_THROW(rig::common::validate(sp)) << sp.label;
  const auto sl10 = reference_specimen("Sandy Loam", 10);
  EXPECT_DOUBLE_EQ(sl10.sand_pct, 73.8);
  EXPECT_DOUBLE_EQ(sl10.height_mm, 43.4);
  // Table 8 prints 1.18 g/cm³ dry bulk density: 314.37 g / (π 4.4² cm² × 4.34 cm) = 1.191.
  EXPECT_NEAR(sl10.dry_bulk_density_g_cm3(), 1.18, 0.02);
  EXPECT_THROW(reference_specimen("clay", 10), std::invalid_argument);
}

TEST(Reference, SpecimenBetweenTable8WaterContentsIsInterpolatedAndLabelled) {
  const auto lo = reference_specimen("loam", 15), hi = reference_specimen("loam", 20);
  const auto mid = reference_specimen_at("Loam", 17.5);
  EXPECT_DOUBLE_EQ(mid.dry_mass_g, 0.5 * (lo.dry_mass_g + hi.dry_mass_g));
  EXPECT_DOUBLE_EQ(mid.height_mm, 0.5 * (lo.height_mm + hi.height_mm));
  EXPECT_DOUBLE_EQ(mid.water_mass_g, mid.dry_mass_g * 0.175);  // dry basis
  EXPECT_NEAR(mid.measured_water_content_pct(), 17.5, 1e-12);
  EXPECT_DOUBLE_EQ(mid.clay_pct, lo.clay_pct);
  EXPECT_NE(mid.label.find("interpolated between 15 and 20 %"), std::string::npos) << mid.label;
  EXPECT_NO_THROW(rig::common::validate(mid));
  // A Table 8 row is returned as it is.
  const auto exact = reference_specimen_at("loam", 20);
  EXPECT_EQ(exact.label, hi.label);
  EXPECT_DOUBLE_EQ(exact.water_mass_g, hi.water_mass_g);
  // No extrapolation of a bed, no unknown texture.
  try {
    reference_specimen_at("loam", 30);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("covers 10-25 %"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reference_specimen_at("loam", 5), std::invalid_argument);
  EXPECT_THROW(reference_specimen_at("clay", 15), std::invalid_argument);
}

TEST(Reference, ParseErrorsNameLineAndColumn) {
  const std::string bad =
      "texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,compressive_force_N,adhesive_force_N\n"
      "loam,10,50,5,abc,0.1\n";
  try {
    parse_force_table(bad, "held-out.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("held-out.csv line 2"), std::string::npos) << m;
    EXPECT_NE(m.find("compressive_force_N"), std::string::npos) << m;
  }
  EXPECT_THROW(parse_force_table("texture\nloam\n", "x.csv"), std::runtime_error);
  EXPECT_THROW(reference_csv("nope.csv"), std::invalid_argument);
}

TEST(Reference, PaperCalibrationKeepsPrintedValues) {
  const auto p = paper_calibration();
  ASSERT_EQ(p.size(), 12u);
  EXPECT_DOUBLE_EQ(p[6].adhesive_exp_n, 1.961);  // Table 13's sandy clay loam 20 %
  EXPECT_DOUBLE_EQ(p[0].surface_energy_as_printed, 12.0);
  EXPECT_EQ(normalize_texture("  Sandy_clay-LOAM "), "sandy clay loam");
}
