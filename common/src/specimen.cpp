#include "rig/common/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "rig/common/reference.hpp"
#include "rig/common/text.hpp"

namespace rig::common {

double Specimen::volume_cm3() const {
  const double r_cm = container.diameter_mm / 20.0;
  return std::numbers::pi * r_cm * r_cm * (height_mm / 10.0);
}
double Specimen::dry_bulk_density_g_cm3() const { return dry_mass_g / volume_cm3(); }
double Specimen::wet_bulk_density_g_cm3() const { return (dry_mass_g + water_mass_g) / volume_cm3(); }
double Specimen::max_water_content_pct() const {
  // Pore volume per gram of grains, 1/rho_d - 1/G_s, filled with water of density rho_w.
  return 100.0 * kWaterDensityGCm3 * (1.0 / dry_bulk_density_g_cm3() - 1.0 / kMaxParticleDensityGCm3);
}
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
std::string fixed(double v, int decimals) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(decimals);
  os << v;
  return os.str();
}
void require(bool ok, const char* field, const std::string& problem) {
  if (!ok) throw SpecimenError(field, problem);
}
void pct(double v, const char* field) {
  require(std::isfinite(v) && v >= 0 && v <= 100, field, num(v) + ": must be 0-100 %");
}
// Label and notes are printed in tables and on terminals: one line of printable text.
void text(const std::string& v, const char* field, std::size_t max_chars) {
  if (auto p = text_problem(v, max_chars)) throw SpecimenError(field, "'" + escape_controls(v.substr(0, 40)) +
                                                                        (v.size() > 40 ? "...'" : "'") + ": " + *p);
}
std::string known_textures() {
  std::string s;
  for (const auto& t : usda_texture_classes()) s += (s.empty() ? "" : ", ") + t;
  return s;
}
}  // namespace

void validate(const Specimen& s) {
  text(s.label, "label", kMaxNameChars);
  text(s.notes, "notes", kMaxNotesChars);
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
  // The grains alone cannot be denser than the mineral they are made of.
  require(rho >= kMinDryBulkDensityGCm3 && rho <= kMaxDryBulkDensityGCm3, "dry_mass_g/height_mm",
          num(rho) + " g/cm^3: the dry bulk density (dry mass / volume) must be " + num(kMinDryBulkDensityGCm3) +
              ".." + num(kMaxDryBulkDensityGCm3) + " (at most the particle density of mineral soils, " +
              num(kMaxDryBulkDensityGCm3) + " g/cm^3 for quartz; " + std::string(kPhaseRelationsSource) + ")");
  // The water must fit in the pores: at most saturation, wet density rho_d + rho_w (1 - rho_d / G_s).
  const double max_water_pct = s.max_water_content_pct();
  const double saturated_wet = rho + kWaterDensityGCm3 * (1.0 - rho / kMaxParticleDensityGCm3);
  require(s.water_content_pct <= max_water_pct, "water_content_pct/pore_volume",
          num(s.water_content_pct) + ": the water does not fit in the soil's pores: wet bulk density " +
              fixed(s.wet_bulk_density_g_cm3(), 3) + " g/cm^3, over the " + fixed(saturated_wet, 3) +
              " g/cm^3 of this soil saturated (dry bulk density " + fixed(rho, 3) + " g/cm^3), which holds at most " +
              fixed(max_water_pct, 1) + " % water (saturation 100 % with a particle density of at most " +
              num(kMaxParticleDensityGCm3) + " g/cm^3; " + std::string(kPhaseRelationsSource) + ")");
}

}  // namespace rig::common
