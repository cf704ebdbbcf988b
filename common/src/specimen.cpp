#include "rig/common/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "rig/common/reference.hpp"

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

const std::vector<std::string>& usda_texture_classes() {
  static const std::vector<std::string> k{"sand",       "loamy sand",      "sandy loam", "loam",
                                          "silt loam",  "silt",            "sandy clay loam", "clay loam",
                                          "silty clay loam", "sandy clay", "silty clay", "clay"};
  return k;
}

SpecimenError::SpecimenError(std::string field, std::string problem)
    : std::invalid_argument("specimen field '" + field + "': " + problem),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

namespace {
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
void require(bool ok, const char* field, const std::string& problem) {
  if (!ok) throw SpecimenError(field, problem);
}
void pct(double v, const char* field) {
  require(std::isfinite(v) && v >= 0 && v <= 100, field, num(v) + ": must be 0-100 %");
}
std::string known_textures() {
  std::string s;
  for (const auto& t : usda_texture_classes()) s += (s.empty() ? "" : ", ") + t;
  return s;
}
}  // namespace

void validate(const Specimen& s) {
  const auto& classes = usda_texture_classes();
  require(std::find(classes.begin(), classes.end(), normalize_texture(s.texture)) != classes.end(), "texture",
          "'" + s.texture + "': not a USDA texture class (" + known_textures() + ")");
  pct(s.sand_pct, "sand_pct");
  pct(s.silt_pct, "silt_pct");
  pct(s.clay_pct, "clay_pct");
  const double sum = s.sand_pct + s.silt_pct + s.clay_pct;
  require(std::abs(sum - 100.0) <= 1.0, "sand_pct+silt_pct+clay_pct",
          num(sum) + ": sand + silt + clay must be 100 +- 1 %");
  pct(s.plastic_limit_pct, "plastic_limit_pct");
  pct(s.liquid_limit_pct, "liquid_limit_pct");
  require(s.plastic_limit_pct <= s.liquid_limit_pct, "plastic_limit_pct",
          num(s.plastic_limit_pct) + ": the plastic limit must not exceed the liquid limit (" +
              num(s.liquid_limit_pct) + " %)");
  require(std::isfinite(s.water_content_pct) && s.water_content_pct >= 0 && s.water_content_pct <= 200,
          "water_content_pct", num(s.water_content_pct) + ": must be 0-200 %");
  require(std::isfinite(s.dry_mass_g) && s.dry_mass_g > 0, "dry_mass_g", num(s.dry_mass_g) + ": must be > 0 g");
  require(std::isfinite(s.water_mass_g) && s.water_mass_g >= 0, "water_mass_g",
          num(s.water_mass_g) + ": must be >= 0 g");
  const double weighed = s.measured_water_content_pct();
  require(std::abs(weighed - s.water_content_pct) <= kWaterContentTolerancePct, "water_content_pct/water_mass_g",
          num(s.water_content_pct) + ": disagrees with the masses, 100 x " + num(s.water_mass_g) + " g / " +
              num(s.dry_mass_g) + " g = " + num(weighed) + " % (tolerance " + num(kWaterContentTolerancePct) +
              " percentage points; water content is on a dry basis)");
  require(std::isfinite(s.container.diameter_mm) && s.container.diameter_mm > 0 &&
              s.container.diameter_mm <= 1000,
          "container.diameter_mm", num(s.container.diameter_mm) + ": must be in (0, 1000] mm");
  require(std::isfinite(s.container.height_mm) && s.container.height_mm > 0 && s.container.height_mm <= 1000,
          "container.height_mm", num(s.container.height_mm) + ": must be in (0, 1000] mm");
  const double max_height_mm = s.container.height_mm * (1.0 + kHeightAboveRimFraction);
  require(std::isfinite(s.height_mm) && s.height_mm > 0 && s.height_mm <= max_height_mm, "height_mm",
          num(s.height_mm) + ": must be in (0, " + num(max_height_mm) + "] mm (the " +
              num(s.container.height_mm) + " mm container plus " + num(100 * kHeightAboveRimFraction) +
              " % heaped above its rim)");
  const double rho = s.dry_bulk_density_g_cm3();
  // Mineral soils: solids ~2.65 g/cm^3, so a dry bulk density outside 0.3..2.65 is a typo.
  require(rho >= 0.3 && rho <= 2.65, "dry_mass_g/height_mm",
          num(rho) + " g/cm^3: the dry bulk density (dry mass / volume) must be 0.3..2.65");
}

}  // namespace rig::common
