#include "rig/common/specimen.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rig::common {

double Specimen::volume_cm3() const {
  const double r_cm = container.diameter_mm / 20.0;
  return std::numbers::pi * r_cm * r_cm * (height_mm / 10.0);
}
double Specimen::dry_bulk_density_g_cm3() const { return dry_mass_g / volume_cm3(); }
double Specimen::wet_bulk_density_g_cm3() const { return (dry_mass_g + water_mass_g) / volume_cm3(); }
double Specimen::measured_water_content_pct() const {
  return dry_mass_g > 0 ? 100.0 * water_mass_g / dry_mass_g : 0.0;
}

namespace {
void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("specimen field '") + field + "': " + why);
}
void pct(double v, const char* field) {
  require(std::isfinite(v) && v >= 0 && v <= 100, field, std::to_string(v) + " is outside [0, 100] %");
}
}  // namespace

void validate(const Specimen& s) {
  require(!s.texture.empty(), "texture", "must not be empty");
  pct(s.sand_pct, "sand_pct");
  pct(s.silt_pct, "silt_pct");
  pct(s.clay_pct, "clay_pct");
  const double sum = s.sand_pct + s.silt_pct + s.clay_pct;
  require(std::abs(sum - 100.0) <= 1.0, "sand_pct+silt_pct+clay_pct",
          "texture fractions sum to " + std::to_string(sum) + " %, expected 100 +- 1 %");
  pct(s.plastic_limit_pct, "plastic_limit_pct");
  pct(s.liquid_limit_pct, "liquid_limit_pct");
  require(s.plastic_limit_pct <= s.liquid_limit_pct, "plastic_limit_pct",
          "plastic limit above liquid limit");
  require(std::isfinite(s.water_content_pct) && s.water_content_pct >= 0 && s.water_content_pct <= 200,
          "water_content_pct", std::to_string(s.water_content_pct) + " is outside [0, 200] %");
  require(std::isfinite(s.dry_mass_g) && s.dry_mass_g > 0, "dry_mass_g", "must be > 0 g");
  require(std::isfinite(s.water_mass_g) && s.water_mass_g >= 0, "water_mass_g", "must be >= 0 g");
  require(std::isfinite(s.container.diameter_mm) && s.container.diameter_mm > 0 &&
              s.container.diameter_mm <= 1000,
          "container.diameter_mm", "must be in (0, 1000] mm");
  require(std::isfinite(s.container.height_mm) && s.container.height_mm > 0 && s.container.height_mm <= 1000,
          "container.height_mm", "must be in (0, 1000] mm");
  require(std::isfinite(s.height_mm) && s.height_mm > 0 && s.height_mm <= 2.0 * s.container.height_mm,
          "height_mm", "must be in (0, 2 x container height] mm");
  const double rho = s.dry_bulk_density_g_cm3();
  // Mineral soils: solids ~2.65 g/cm^3, so a dry bulk density outside 0.3..2.65 is a typo.
  require(rho >= 0.3 && rho <= 2.65, "dry_mass_g/height_mm",
          "dry bulk density " + std::to_string(rho) + " g/cm^3 is outside 0.3..2.65");
}

}  // namespace rig::common
