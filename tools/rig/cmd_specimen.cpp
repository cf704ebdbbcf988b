// rig specimen add|list|show: soil specimens in the database (paper §2.1, §2.5, Tables 1 and 8).
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_registry.hpp"
#include "rig/common/reference.hpp"
#include "rig/common/specimen.hpp"
#include "rig/db/store.hpp"

namespace {

using rig::common::Specimen;

// The flag that sets each Specimen field, for validate()'s errors ("--water 500: must be
// 0-200 %", not the database column).
std::string flag_of(const std::string& field) {
  static const std::pair<const char*, const char*> k[] = {
      {"texture", "--texture"},
      {"sand_pct", "--sand"},
      {"silt_pct", "--silt"},
      {"clay_pct", "--clay"},
      {"sand_pct+silt_pct+clay_pct", "--sand + --silt + --clay"},
      {"plastic_limit_pct", "--pl"},
      {"liquid_limit_pct", "--ll"},
      {"water_content_pct", "--water"},
      {"water_content_pct/water_mass_g", "--water (against --water-mass / --dry-mass)"},
      {"dry_mass_g", "--dry-mass"},
      {"water_mass_g", "--water-mass"},
      {"height_mm", "--height"},
      {"dry_mass_g/height_mm", "--dry-mass / --height"},
      {"container.diameter_mm", "--container-diameter"},
      {"container.height_mm", "--container-height"},
  };
  for (const auto& [f, flag] : k)
    if (field == f) return flag;
  return field;
}

// validate() with the error in terms of this command's flags: a usage error (exit 2).
void check_flags(const Specimen& s) {
  try {
    rig::common::validate(s);
  } catch (const rig::common::SpecimenError& e) {
    throw CLI::ValidationError("specimen add: " + flag_of(e.field()) + " " + e.problem());
  }
}

// A specimen of the paper: Table 1 (texture fractions, Atterberg limits) joined with the
// Table 8 row (dry soil mass, water mass, height) of that texture and water content, from
// the shipped reference tables (common/reference/). Container: 88 mm x 40 mm (paper §2.1).
Specimen from_reference(const std::string& texture, double water_pct) {
  const std::string t = rig::common::normalize_texture(texture);
  bool known = false;
  for (const auto& r : rig::common::reference_specimens()) {
    if (r.texture != t) continue;
    known = true;
    if (std::abs(water_pct - r.water_content_pct) >= 1e-9) continue;
    Specimen s = r;
    s.label.clear();
    s.notes = "from the paper: Table 1 (soil) and Table 8 (masses, height)";
    return s;
  }
  if (!known)
    throw std::runtime_error("--from-reference: no soil '" + texture +
                             "' in the paper's Table 1 (sandy loam, sandy clay loam, loam)");
  std::ostringstream os;
  os << "--from-reference '" << texture << "': Table 8 has water contents 10, 15, 20 and 25 %, not " << water_pct;
  throw std::runtime_error(os.str());
}

nlohmann::ordered_json to_json(const rig::db::SpecimenRecord& r) {
  const auto& s = r.specimen;
  return {{"id", r.id},
          {"label", s.label},
          {"texture", s.texture},
          {"sand_pct", s.sand_pct},
          {"silt_pct", s.silt_pct},
          {"clay_pct", s.clay_pct},
          {"plastic_limit_pct", s.plastic_limit_pct},
          {"liquid_limit_pct", s.liquid_limit_pct},
          {"plasticity_index_pct", s.plasticity_index_pct()},
          {"water_content_pct", s.water_content_pct},
          {"dry_mass_g", s.dry_mass_g},
          {"water_mass_g", s.water_mass_g},
          {"container_diameter_mm", s.container.diameter_mm},
          {"container_height_mm", s.container.height_mm},
          {"height_mm", s.height_mm},
          {"dry_bulk_density_g_cm3", r.dry_bulk_density_g_cm3()},
          {"wet_bulk_density_g_cm3", r.wet_bulk_density_g_cm3()},
          {"notes", s.notes},
          {"created_at", r.created_at}};
}

struct AddArgs {
  Specimen s;
  std::string from_reference;
  std::string operator_name;
};

void add_specimen_add(CLI::App* spec, rig::cli::GlobalOptions& global) {
  auto args = std::make_shared<AddArgs>();
  auto* add = spec->add_subcommand("add", "Add a specimen (prints its id and derived bulk densities)");
  auto& s = args->s;
  auto* o_ref = add->add_option("--from-reference", args->from_reference,
                                "fill texture, Atterberg limits, masses and height from the paper's Table 1 and "
                                "Table 8 for this texture (with --water 10|15|20|25); other options override");
  auto* o_texture = add->add_option("--texture", s.texture, "USDA texture class, e.g. \"sandy loam\" (case and spacing ignored)");
  auto* o_sand = add->add_option("--sand", s.sand_pct, "sand fraction, %");
  auto* o_silt = add->add_option("--silt", s.silt_pct, "silt fraction, %");
  auto* o_clay = add->add_option("--clay", s.clay_pct, "clay fraction, %");
  auto* o_pl = add->add_option("--pl,--plastic-limit", s.plastic_limit_pct, "plastic limit, %");
  auto* o_ll = add->add_option("--ll,--liquid-limit", s.liquid_limit_pct, "liquid limit, %");
  add->add_option("--water", s.water_content_pct, "water content (dry basis), %")->required();
  auto* o_dry = add->add_option("--dry-mass", s.dry_mass_g, "dry soil mass, g");
  auto* o_wmass = add->add_option("--water-mass", s.water_mass_g, "water mass, g");
  auto* o_height = add->add_option("--height", s.height_mm, "soil height in the container, mm");
  auto* o_cd = add->add_option("--container-diameter", s.container.diameter_mm, "container diameter, mm (default 88)");
  auto* o_ch = add->add_option("--container-height", s.container.height_mm, "container height, mm (default 40)");
  auto* o_label = add->add_option("--label", s.label, "technician's identifier");
  auto* o_notes = add->add_option("--notes", s.notes, "free text");
  add->add_option("--operator", args->operator_name, "who prepared it (audit log; default: the OS user)");
  add->callback([args, &global, o_ref, o_texture, o_sand, o_silt, o_clay, o_pl, o_ll, o_dry, o_wmass, o_height, o_cd,
                 o_ch, o_label, o_notes] {
    Specimen typed = args->s;
    Specimen out = typed;
    if (o_ref->count()) {
      out = from_reference(args->from_reference, typed.water_content_pct);
      // Explicit options win over the reference values.
      if (o_texture->count()) out.texture = typed.texture;
      if (o_sand->count()) out.sand_pct = typed.sand_pct;
      if (o_silt->count()) out.silt_pct = typed.silt_pct;
      if (o_clay->count()) out.clay_pct = typed.clay_pct;
      if (o_pl->count()) out.plastic_limit_pct = typed.plastic_limit_pct;
      if (o_ll->count()) out.liquid_limit_pct = typed.liquid_limit_pct;
      if (o_dry->count()) out.dry_mass_g = typed.dry_mass_g;
      if (o_wmass->count()) out.water_mass_g = typed.water_mass_g;
      if (o_height->count()) out.height_mm = typed.height_mm;
      if (o_cd->count()) out.container.diameter_mm = typed.container.diameter_mm;
      if (o_ch->count()) out.container.height_mm = typed.container.height_mm;
      if (o_notes->count()) out.notes = typed.notes;
      out.label = o_label->count() ? typed.label : "";
    } else {
      std::string missing;
      for (auto* o : {o_texture, o_sand, o_silt, o_clay, o_pl, o_ll, o_dry, o_wmass, o_height})
        if (!o->count()) missing += " " + o->get_name();
      if (!missing.empty())
        throw std::runtime_error("specimen add: missing" + missing + " (or use --from-reference TEXTURE)");
    }
    out.texture = rig::common::normalize_texture(out.texture);
    check_flags(out);
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    store.set_operator(args->operator_name);
    const rig::db::Id id = store.add_specimen(out);
    const auto rec = store.specimen(id);
    std::cout << "specimen " << id << " added: " << out.texture << ", " << out.water_content_pct << " % water"
              << (out.label.empty() ? "" : " (" + out.label + ")") << "\n"
              << std::fixed << std::setprecision(3) << "  dry bulk density " << rec->dry_bulk_density_g_cm3() << " g/cm3, wet bulk density "
              << rec->wet_bulk_density_g_cm3() << " g/cm3 (derived: masses / pi (d/2)^2 h)\n";
  });
}

void add_specimen_list(CLI::App* spec, rig::cli::GlobalOptions& global) {
  auto list_json = std::make_shared<bool>(false);
  auto* list = spec->add_subcommand("list", "List the specimens");
  list->add_flag("--json", *list_json, "JSON array");
  list->callback([list_json, &global] {
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global), rig::db::OpenMode::read_only);
    const auto all = store.list_specimens();
    if (*list_json) {
      nlohmann::ordered_json j = nlohmann::ordered_json::array();
      for (const auto& r : all) j.push_back(to_json(r));
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << std::left << std::setw(5) << "id" << std::setw(18) << "texture" << std::setw(9) << "water_%"
              << std::setw(11) << "dry_g/cm3" << std::setw(11) << "wet_g/cm3" << std::setw(10) << "height_mm"
              << "label\n";
    for (const auto& r : all) {
      const auto& s = r.specimen;
      std::ostringstream line;
      line << std::left << std::setw(5) << r.id << std::setw(18) << s.texture << std::setw(9) << s.water_content_pct
           << std::fixed << std::setprecision(3) << std::setw(11) << r.dry_bulk_density_g_cm3() << std::setw(11)
           << r.wet_bulk_density_g_cm3() << std::setprecision(1) << std::setw(10) << s.height_mm << s.label;
      std::cout << line.str() << "\n";
    }
  });
}

void add_specimen_show(CLI::App* spec, rig::cli::GlobalOptions& global) {
  auto show_id = std::make_shared<rig::db::Id>(0);
  auto* show = spec->add_subcommand("show", "Show one specimen as JSON");
  show->add_option("id", *show_id, "specimen id")->required();
  show->callback([show_id, &global] {
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global), rig::db::OpenMode::read_only);
    const auto r = store.specimen(*show_id);
    if (!r) throw std::runtime_error("no specimen " + std::to_string(*show_id) + " (see `rig specimen list`)");
    std::cout << to_json(*r).dump(2) << "\n";
  });
}

void add_specimen_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* spec = app.add_subcommand("specimen", "Soil specimens");
  spec->require_subcommand(1);
  add_specimen_add(spec, global);
  add_specimen_list(spec, global);
  add_specimen_show(spec, global);
}

const bool registered = rig::cli::register_group("specimen", &add_specimen_commands);

}  // namespace
