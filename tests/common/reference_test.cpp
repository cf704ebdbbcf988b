// The shipped reference tables: embedded, parsed, and consistent with the paper.
#include <gtest/gtest.h>

#include <algorithm>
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

// Table 11: the same twelve conditions at 50 mm/min penetration (5 mm/min extraction).
// The paper's tables, not its Discussion's "three-fold", give the rate effect: compression
// 1.2-2.6 times higher at 500 than at 50 mm/min per condition.
TEST(Reference, Table11IsEmbeddedAndMatchesTable10sConditions) {
  const auto t11 = parse_force_table(reference_csv("forces_50mm_min.csv"), "forces_50mm_min.csv");
  const auto t10 = parse_force_table(reference_csv("forces_500mm_min.csv"), "forces_500mm_min.csv");
  ASSERT_EQ(t11.size(), 12u);
  ASSERT_EQ(t10.size(), t11.size());
  EXPECT_EQ(t11[0].texture, "sandy loam");
  EXPECT_DOUBLE_EQ(t11[0].compressive_n, 35.011);
  EXPECT_DOUBLE_EQ(t11[11].adhesive_n, 2.216);  // loam 25 %: §3.1's 2.22 N at 50 mm/min
  double ratio_min = HUGE_VAL, ratio_max = 0;
  for (std::size_t i = 0; i < t11.size(); ++i) {
    EXPECT_EQ(t11[i].texture, t10[i].texture) << i;
    EXPECT_DOUBLE_EQ(t11[i].water_content_pct, t10[i].water_content_pct) << i;
    EXPECT_DOUBLE_EQ(t11[i].penetration_speed_mm_min, 50.0);
    EXPECT_DOUBLE_EQ(t11[i].extraction_speed_mm_min, 5.0);
    const double ratio = t10[i].compressive_n / t11[i].compressive_n;
    ratio_min = std::min(ratio_min, ratio);
    ratio_max = std::max(ratio_max, ratio);
  }
  EXPECT_NEAR(ratio_min, 1.20, 0.005);
  EXPECT_NEAR(ratio_max, 2.61, 0.005);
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

namespace {
const std::string kForceHeader =
    "texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,compressive_force_N,adhesive_force_N\n";
std::string force_table_error(const std::string& rows) {
  try {
    parse_force_table(kForceHeader + rows, "held-out.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// A number is the whole field (std::from_chars, nothing after it), finite and in range;
// the error names the file, the line and the column.
TEST(Reference, NumbersAreStrictAndRangeChecked) {
  auto e = force_table_error("loam,10,50,5,3N,0.1\n");  // was read as 3
  EXPECT_NE(e.find("held-out.csv line 2, column 'compressive_force_N'"), std::string::npos) << e;
  EXPECT_NE(e.find("3N"), std::string::npos) << e;
  e = force_table_error("loam,10,50,5,\"12,5\",0.1\n");  // decimal comma, quoted: was read as 12
  EXPECT_NE(e.find("line 2, column 'compressive_force_N'"), std::string::npos) << e;
  e = force_table_error("loam,10,50,5,12,5,0.1\n");  // decimal comma, unquoted: one field too many
  EXPECT_NE(e.find("held-out.csv line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("7 fields"), std::string::npos) << e;
  e = force_table_error("loam,10,50,5,1e400,0.1\n");
  EXPECT_NE(e.find("line 2, column 'compressive_force_N'"), std::string::npos) << e;
  e = force_table_error("loam,10,50,5,nan,0.1\n");
  EXPECT_NE(e.find("column 'compressive_force_N'"), std::string::npos) << e;
  e = force_table_error("loam,10,50,5,-1,0.1\n");  // a peak compressive force is >= 0
  EXPECT_NE(e.find("column 'compressive_force_N'"), std::string::npos) << e;
  e = force_table_error("loam,10,0,5,1,0.1\n");  // speeds > 0
  EXPECT_NE(e.find("column 'penetration_speed_mm_min'"), std::string::npos) << e;
  e = force_table_error("loam,10,50,-5,1,0.1\n");
  EXPECT_NE(e.find("column 'extraction_speed_mm_min'"), std::string::npos) << e;
  e = force_table_error("loam,250,50,5,1,0.1\n");  // water content 0-200 %
  EXPECT_NE(e.find("column 'water_content_pct'"), std::string::npos) << e;
  // An optional replicate count: a whole number; 1e300 was cast to int (undefined behaviour).
  e = force_table_error("loam,10,50,5,1,0.1\n").empty() ? "" : "unexpected";
  EXPECT_EQ(e, "");
  try {
    parse_force_table(kForceHeader.substr(0, kForceHeader.size() - 1) + ",n\nloam,10,50,5,1,0.1,1e300\n", "f.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("f.csv line 2, column 'n'"), std::string::npos) << err.what();
  }
  // The line is the file's line, past blank lines.
  e = force_table_error("loam,10,50,5,1,0.1\n\nloam,15,50,5,x,0.1\n");
  EXPECT_NE(e.find("held-out.csv line 4"), std::string::npos) << e;
  // The adhesive force is read as a magnitude (Table 10 prints it positive, some tables negative).
  EXPECT_DOUBLE_EQ(parse_force_table(kForceHeader + "loam,10,50,5,1,-0.25\n", "x.csv").at(0).adhesive_n, 0.25);
}

TEST(Reference, PaperCalibrationKeepsPrintedValues) {
  const auto p = paper_calibration();
  ASSERT_EQ(p.size(), 12u);
  EXPECT_DOUBLE_EQ(p[6].adhesive_exp_n, 1.961);  // Table 13's sandy clay loam 20 %
  EXPECT_DOUBLE_EQ(p[0].surface_energy_as_printed, 12.0);
  EXPECT_EQ(normalize_texture("  Sandy_clay-LOAM "), "sandy clay loam");
}
