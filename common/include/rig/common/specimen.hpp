#pragma once
#include <string>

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
};

// Throws std::invalid_argument naming the field: negative masses, texture fractions not
// summing to 100 % (+-1), plastic limit above liquid limit, non-positive height, ...
// A height above the container is accepted: Table 8 prints 43.4 mm in a 40 mm container.
void validate(const Specimen& s);

}  // namespace rig::common
