// validate(Specimen) refuses what no soil can be: more water than the pores hold (the wet
// density that far over the saturated one), and labels or notes that are not one line of
// printable text or are too long; the paper's own specimens (Table 8) all pass.
#include <gtest/gtest.h>

#include <string>

#include "rig/common/reference.hpp"
#include "rig/common/specimen.hpp"
#include "rig/common/text.hpp"

namespace rig::common {
namespace {

SpecimenError error_of(const Specimen& s) {
  try {
    validate(s);
  } catch (const SpecimenError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return SpecimenError("", "");
}

TEST(SpecimenPlausibility, ThePapersSpecimensPass) {
  for (const auto& s : reference_specimens()) {
    EXPECT_NO_THROW(validate(s)) << s.texture << " " << s.water_content_pct;
    EXPECT_LT(s.water_content_pct, s.max_water_content_pct()) << s.texture << " " << s.water_content_pct;
  }
}

// 150 % water in 40 mm of soil holding 325 g of grains: a wet bulk density of 3.345 g/cm^3,
// heavier than the grains themselves; the water cannot fit in the pores.
TEST(SpecimenPlausibility, MoreWaterThanThePoresHoldIsRefusedNamingTheLimitAndItsSource) {
  Specimen s = reference_specimen("sandy loam", 10);
  s.height_mm = 40;
  s.dry_mass_g = 325.5;
  s.water_content_pct = 150;
  s.water_mass_g = 1.5 * s.dry_mass_g;
  EXPECT_NEAR(s.wet_bulk_density_g_cm3(), 3.345, 0.001);
  const auto e = error_of(s);
  EXPECT_EQ(e.field(), "water_content_pct/pore_volume");
  const std::string p = e.problem();
  EXPECT_EQ(p.rfind("150: the water does not fit in the soil's pores: wet bulk density 3.345 g/cm^3, over the 1.851", 0), 0u) << p;
  EXPECT_NE(p.find("particle density of at most 2.75 g/cm^3"), std::string::npos) << p;
  EXPECT_NE(p.find("Craig's Soil Mechanics"), std::string::npos) << p;
  EXPECT_NE(p.find("holds at most 38.4 % water"), std::string::npos) << p;  // (1/1.338 - 1/2.75) x 100 %

  // Just below saturation is a soil; just above is not.
  s.water_content_pct = s.max_water_content_pct() - 0.1;
  s.water_mass_g = s.water_content_pct / 100 * s.dry_mass_g;
  EXPECT_NO_THROW(validate(s));
  s.water_content_pct = s.max_water_content_pct() + 0.1;
  s.water_mass_g = s.water_content_pct / 100 * s.dry_mass_g;
  EXPECT_EQ(error_of(s).field(), "water_content_pct/pore_volume");
}

TEST(SpecimenPlausibility, ADryDensityOverTheParticleDensityNamesItsSource) {
  Specimen s = reference_specimen("sandy loam", 10);
  s.dry_mass_g = 750;  // 2.84 g/cm^3 in 43.4 mm
  s.water_mass_g = 75;
  const auto e = error_of(s);
  EXPECT_EQ(e.field(), "dry_mass_g/height_mm");
  EXPECT_NE(e.problem().find("must be 0.3..2.65"), std::string::npos) << e.problem();
  EXPECT_NE(e.problem().find("Craig's Soil Mechanics"), std::string::npos) << e.problem();
}

TEST(SpecimenPlausibility, LabelAndNotesAreOneLineOfPrintableTextWithALimit) {
  Specimen s = reference_specimen("sandy loam", 10);
  s.label = "B-7\x1b[2J";
  auto e = error_of(s);
  EXPECT_EQ(e.field(), "label");
  EXPECT_NE(e.problem().find("ESC (0x1b) at character 4"), std::string::npos) << e.problem();
  EXPECT_NE(e.problem().find("'B-7\\e[2J'"), std::string::npos) << e.problem();  // the value shown escaped
  s.label = std::string(kMaxNameChars + 1, 'x');
  e = error_of(s);
  EXPECT_EQ(e.field(), "label");
  EXPECT_NE(e.problem().find("101 characters: at most 100"), std::string::npos) << e.problem();
  s.label = std::string(kMaxNameChars, 'x');
  EXPECT_NO_THROW(validate(s));

  s.notes = "sieved\r\nstatus: completed";
  e = error_of(s);
  EXPECT_EQ(e.field(), "notes");
  EXPECT_NE(e.problem().find("CR (0x0d)"), std::string::npos) << e.problem();
  s.notes = std::string(kMaxNotesChars + 1, 'n');
  EXPECT_NE(error_of(s).problem().find("at most 1000"), std::string::npos);
}

}  // namespace
}  // namespace rig::common
