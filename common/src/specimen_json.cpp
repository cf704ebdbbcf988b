#include "rig/common/specimen_json.hpp"

namespace rig::common {

nlohmann::ordered_json specimen_fields_json(const Specimen& s) {
  return {{"label", s.label},
          {"texture", s.texture},
          {"sand_pct", s.sand_pct},
          {"silt_pct", s.silt_pct},
          {"clay_pct", s.clay_pct},
          {"plastic_limit_pct", s.plastic_limit_pct},
          {"liquid_limit_pct", s.liquid_limit_pct},
          {"water_content_pct", s.water_content_pct},
          {"dry_mass_g", s.dry_mass_g},
          {"water_mass_g", s.water_mass_g},
          {"container_diameter_mm", s.container.diameter_mm},
          {"container_height_mm", s.container.height_mm},
          {"height_mm", s.height_mm},
          {"notes", s.notes}};
}

Specimen specimen_from_fields_json(const nlohmann::json& j) {
  Specimen s;
  s.label = j.at("label").get<std::string>();
  s.texture = j.at("texture").get<std::string>();
  s.sand_pct = j.at("sand_pct").get<double>();
  s.silt_pct = j.at("silt_pct").get<double>();
  s.clay_pct = j.at("clay_pct").get<double>();
  s.plastic_limit_pct = j.at("plastic_limit_pct").get<double>();
  s.liquid_limit_pct = j.at("liquid_limit_pct").get<double>();
  s.water_content_pct = j.at("water_content_pct").get<double>();
  s.dry_mass_g = j.at("dry_mass_g").get<double>();
  s.water_mass_g = j.at("water_mass_g").get<double>();
  s.container.diameter_mm = j.at("container_diameter_mm").get<double>();
  s.container.height_mm = j.at("container_height_mm").get<double>();
  s.height_mm = j.at("height_mm").get<double>();
  s.notes = j.at("notes").get<std::string>();
  return s;
}

}  // namespace rig::common
