#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "rig/common/csv.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/reference.hpp"
#include "rig/common/specimen.hpp"
#include "rig/common/time.hpp"

using namespace rig::common;

namespace {
Specimen table8_sandy_loam_10() { return reference_specimen("sandy loam", 10); }
}  // namespace

TEST(Specimen, DerivedDensitiesFromTable8) {
  auto s = table8_sandy_loam_10();
  EXPECT_NO_THROW(validate(s));
  // V = pi 4.4^2 4.34 = 263.96 cm^3 -> 1.191 g/cm^3 (Table 8 prints 1.18 +- 0.08, the mean
  // of ten replicates' densities, not the density of the mean masses).
  EXPECT_NEAR(s.volume_cm3(), 263.96, 0.01);
  EXPECT_NEAR(s.dry_bulk_density_g_cm3(), 1.191, 0.001);
  EXPECT_NEAR(s.dry_bulk_density_g_cm3(), 1.18, 0.08);
  EXPECT_NEAR(s.wet_bulk_density_g_cm3(), 1.30, 0.08);
  EXPECT_NEAR(s.measured_water_content_pct(), 10.0, 0.01);  // dry basis
  EXPECT_NEAR(s.plasticity_index_pct(), 16.441, 1e-9);
}

TEST(Specimen, RejectsNonsense) {
  auto s = table8_sandy_loam_10();
  s.clay_pct = 40;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = table8_sandy_loam_10();
  s.plastic_limit_pct = 30;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = table8_sandy_loam_10();
  s.dry_mass_g = -1;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = table8_sandy_loam_10();
  s.height_mm = 0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = table8_sandy_loam_10();
  s.dry_mass_g = 3143.7;  // a slipped decimal point: 11.9 g/cm^3
  EXPECT_THROW(validate(s), std::invalid_argument);
}

TEST(Specimen, TextureIsAUsdaClassInAnySpelling) {
  auto s = table8_sandy_loam_10();
  s.texture = "  Sandy   LOAM ";
  EXPECT_NO_THROW(validate(s));
  EXPECT_EQ(normalize_texture(s.texture), "sandy loam");
  EXPECT_EQ(usda_texture_classes().size(), 12u);
  for (const auto& t : usda_texture_classes()) {
    s.texture = t;
    EXPECT_NO_THROW(validate(s)) << t;
  }
  s.texture = "sandy gravel";
  try {
    validate(s);
    FAIL() << "sandy gravel accepted";
  } catch (const SpecimenError& e) {
    EXPECT_EQ(e.field(), "texture");
    EXPECT_NE(e.problem().find("'sandy gravel': not a USDA texture class"), std::string::npos) << e.problem();
  }
  s.texture = "";
  EXPECT_THROW(validate(s), SpecimenError);
}

TEST(Specimen, WaterContentMustAgreeWithTheMasses) {
  auto s = table8_sandy_loam_10();  // 31.44 g / 314.37 g = 10.001 %
  s.water_content_pct = 10.0 + kWaterContentTolerancePct - 0.01;
  EXPECT_NO_THROW(validate(s));
  s.water_content_pct = 10.0 + kWaterContentTolerancePct + 0.01;
  try {
    validate(s);
    FAIL() << "10.51 % typed for 10.0 % weighed accepted";
  } catch (const SpecimenError& e) {
    EXPECT_EQ(e.field(), "water_content_pct/water_mass_g");
    // Names both: the typed value and the masses with what they give.
    EXPECT_NE(e.problem().find("10.51: disagrees with the masses, 100 x 31.44 g / 314.37 g = 10.0"),
              std::string::npos)
        << e.problem();
  }
  // Every Table 8 row passes (the paper's own masses).
  for (const char* t : {"sandy loam", "sandy clay loam", "loam"})
    for (double w : {10.0, 15.0, 20.0, 25.0}) EXPECT_NO_THROW(validate(reference_specimen(t, w))) << t << " " << w;
}

TEST(Specimen, HeightMayStandAboveTheRimByAtMostTenPercent) {
  auto s = table8_sandy_loam_10();
  ASSERT_DOUBLE_EQ(s.container.height_mm, 40.0);
  s.height_mm = 43.4;  // Table 8, sandy loam 10 %
  EXPECT_NO_THROW(validate(s));
  s.height_mm = 44.0;
  EXPECT_NO_THROW(validate(s));
  s.height_mm = 44.1;
  try {
    validate(s);
    FAIL() << "44.1 mm in a 40 mm container accepted";
  } catch (const SpecimenError& e) {
    EXPECT_EQ(e.field(), "height_mm");
    EXPECT_EQ(e.problem().rfind("44.1: must be in (0, 44] mm", 0), 0u) << e.problem();
  }
}

TEST(Specimen, ProblemStartsWithTheValue) {
  auto s = table8_sandy_loam_10();
  s.water_content_pct = 500;
  s.water_mass_g = 5.0 * s.dry_mass_g;
  try {
    validate(s);
    FAIL();
  } catch (const SpecimenError& e) {
    EXPECT_EQ(e.field(), "water_content_pct");
    EXPECT_EQ(e.problem(), "500: must be 0-200 %");
    EXPECT_STREQ(e.what(), "specimen field 'water_content_pct': 500: must be 0-200 %");
  }
}

TEST(Csv, Rfc4180QuotingAndParsing) {
  std::ostringstream os;
  CsvWriter w(os);
  w.row({"a", "b,c", "say \"hi\"", "line\nbreak"});
  EXPECT_EQ(os.str(), "a,\"b,c\",\"say \"\"hi\"\"\",\"line\nbreak\"\r\n");
  auto rows = parse_csv(os.str() + "1,2,,4\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][1], "b,c");
  EXPECT_EQ(rows[0][2], "say \"hi\"");
  EXPECT_EQ(rows[0][3], "line\nbreak");
  EXPECT_EQ(rows[1][2], "");
  EXPECT_EQ(rows[1].size(), 4u);
  EXPECT_THROW(parse_csv("a,\"open\n"), std::runtime_error);
  EXPECT_EQ(csv_number(1.5), "1.5");
}

TEST(Descriptive, MeanSdCv) {
  std::vector<double> x{2, 4, 4, 4, 5, 5, 7, 9};
  auto s = summarize(x);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-12);  // sample SD
  EXPECT_NEAR(s.cv_pct, 100.0 * std::sqrt(32.0 / 7.0) / 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 2);
  EXPECT_DOUBLE_EQ(s.max, 9);
  EXPECT_EQ(summarize(std::vector<double>{}).n, 0u);
}

TEST(Time, Iso8601) {
  EXPECT_EQ(iso8601_utc_from_ns(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(iso8601_utc_from_ns(1'781'244'180'123'000'000LL), "2026-06-12T06:03:00.123Z");
}
