#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rig::common {

// The specimen container (paper §2.1, §2.6): acrylic cylinder 88 mm diameter, 40 mm high.
struct Container {
  double diameter_mm = 88.0;
  double height_mm = 40.0;
};

// A soil specimen as prepared for one trial (paper §2.1, §2.5, Tables 1 and 8).
// Water content is on a dry basis (water mass / dry soil mass): Table 8's masses fit
// that (31.44 g / 314.37 g = 10.0 %), although §2.5 of the paper says "wet basis".
// Bulk densities are derived from masses and height, never typed.
struct Specimen {
  std::string label;             // technician's identifier
  std::string texture;           // "sandy loam", "sandy clay loam", "loam", ...
  double sand_pct = 0, silt_pct = 0, clay_pct = 0;
  double plastic_limit_pct = 0, liquid_limit_pct = 0;
  double water_content_pct = 0;  // target water content, dry basis
  double dry_mass_g = 0;
  double water_mass_g = 0;
  Container container;
  double height_mm = 0;          // specimen (soil) height in the container
  std::string notes;

  double plasticity_index_pct() const { return liquid_limit_pct - plastic_limit_pct; }
  double volume_cm3() const;              // pi (d/2)^2 h
  double dry_bulk_density_g_cm3() const;  // dry mass / volume (paper §2.5)
  double wet_bulk_density_g_cm3() const;  // (dry + water) / volume
  double measured_water_content_pct() const;  // 100 * water / dry
  // The water content at which the pores are full (saturation 1) for this dry bulk density
  // and the densest mineral grains (kMaxParticleDensityGCm3): no more water fits.
  double max_water_content_pct() const;
};

// The twelve USDA soil texture classes (USDA Soil Survey Manual, texture triangle), in
// the lower-case spelling the database stores; the paper's three soils are among them.
const std::vector<std::string>& usda_texture_classes();

// A specimen field that fails validate(): `field` is the Specimen member
// ("water_content_pct", or two joined by '/' or '+' when they disagree with each other),
// `problem` starts with the offending value ("500: must be 0-200 %"), so a front end can
// name its own flag or column instead of the member.
class SpecimenError : public std::invalid_argument {
 public:
  SpecimenError(std::string field, std::string problem);
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_, problem_;
};

// Tolerance between the typed water content and the one weighed (100 water / dry mass),
// in percentage points: a 0.1 g balance reading ~300 g of soil and ~30 g of water gives
// far less; Table 8's twelve rows agree within 0.02.
inline constexpr double kWaterContentTolerancePct = 0.5;
// The soil may stand above the container's rim by at most this fraction of its height:
// Table 8 prints 43.4 mm of sandy loam in the 40 mm container (paper §2.1), 8.5 % above.
inline constexpr double kHeightAboveRimFraction = 0.10;

// What a soil can be (phase relations: Knappett & Craig, Craig's Soil Mechanics, 8th ed.,
// 2012, §1.5, where the particle specific gravity G_s of most soils lies in 2.6-2.8). The dry
// bulk density is at most the grains' own density, 2.65 g/cm^3 for quartz, the usual value
// for mineral soils; the water fits in the pores only, so the water content is at most
// rho_w (1/rho_d - 1/G_s) and the wet density at most rho_d + rho_w (1 - rho_d/G_s), taken
// with G_s = 2.75 (the densest common soils) so that only the impossible is refused.
inline constexpr double kMinDryBulkDensityGCm3 = 0.3;
inline constexpr double kMaxDryBulkDensityGCm3 = 2.65;
inline constexpr double kMaxParticleDensityGCm3 = 2.75;
inline constexpr double kWaterDensityGCm3 = 1.0;
inline constexpr const char* kPhaseRelationsSource = "phase relations, Craig's Soil Mechanics, 8th ed., §1.5";

// Throws SpecimenError naming the field: a label or notes that are not one line of
// printable text (rig/common/text.hpp) or longer than kMaxNameChars / kMaxNotesChars, a
// texture outside the USDA classes, negative masses, texture fractions not summing to
// 100 % (+-1), plastic limit above liquid limit, a water content that disagrees with the
// masses (kWaterContentTolerancePct), a height outside (0, container height x
// (1 + kHeightAboveRimFraction)], a dry bulk density outside 0.3..2.65 g/cm^3, more water
// than the pores hold (max_water_content_pct).
void validate(const Specimen& s);

}  // namespace rig::common
