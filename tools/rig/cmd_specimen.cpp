// rig specimen add|edit|list|show: soil specimens in the database (paper §2.1, §2.5, Tables 1
// and 8). `edit` changes a specimen in place while no trial uses it, else stores the
// correction as a new version that supersedes it (db::Store::edit_specimen).
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_registry.hpp"
#include "field_text.hpp"
#include "input_checks.hpp"
#include "rig/common/reference.hpp"
#include "rig/common/specimen.hpp"
#include "rig/common/text.hpp"
#include "rig/control/records_json.hpp"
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
      {"water_content_pct/pore_volume", "--water (with --dry-mass, --water-mass and --height)"},
      {"label", "--label"},
      {"notes", "--notes"},
  };
  for (const auto& [f, flag] : k)
    if (field == f) return flag;
  return field;
}

// validate() with the error in terms of this command's flags: a usage error (exit 2).
void check_flags(const Specimen& s, const std::string& command) {
  try {
    rig::common::validate(s);
  } catch (const rig::common::SpecimenError& e) {
    throw CLI::ValidationError("specimen " + command + ": " + flag_of(e.field()) + " " + e.problem());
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

struct AddArgs {
  Specimen s;
  std::string from_reference;
  std::string operator_name;
};

// The options that set a Specimen's fields, shared by `add` and `edit` (same flags, same
// checks); the values typed land in AddArgs::s, count() says which were given.
struct SpecimenFlags {
  CLI::Option *ref, *texture, *sand, *silt, *clay, *pl, *ll, *water, *dry, *wmass, *height, *cd, *ch, *label, *notes;
};

SpecimenFlags add_specimen_flags(CLI::App* cmd, AddArgs& args) {
  auto& s = args.s;
  SpecimenFlags f{};
  f.ref = cmd->add_option("--from-reference", args.from_reference,
                          "fill texture, Atterberg limits, masses and height from the paper's Table 1 and "
                          "Table 8 for this texture (with --water 10|15|20|25); other options override");
  f.texture = cmd->add_option("--texture", s.texture, "USDA texture class, e.g. \"sandy loam\" (case and spacing ignored)");
  f.sand = cmd->add_option("--sand", s.sand_pct, "sand fraction, %");
  f.silt = cmd->add_option("--silt", s.silt_pct, "silt fraction, %");
  f.clay = cmd->add_option("--clay", s.clay_pct, "clay fraction, %");
  f.pl = cmd->add_option("--pl,--plastic-limit", s.plastic_limit_pct, "plastic limit, %");
  f.ll = cmd->add_option("--ll,--liquid-limit", s.liquid_limit_pct, "liquid limit, %");
  f.water = cmd->add_option("--water", s.water_content_pct, "water content (dry basis), %");
  f.dry = cmd->add_option("--dry-mass", s.dry_mass_g, "dry soil mass, g");
  f.wmass = cmd->add_option("--water-mass", s.water_mass_g, "water mass, g");
  f.height = cmd->add_option("--height", s.height_mm, "soil height in the container, mm");
  f.cd = cmd->add_option("--container-diameter", s.container.diameter_mm, "container diameter, mm (default 88)");
  f.ch = cmd->add_option("--container-height", s.container.height_mm, "container height, mm (default 40)");
  f.label = cmd->add_option("--label", s.label,
                            "technician's identifier (one line, at most " + std::to_string(rig::common::kMaxNameChars) +
                                " characters)");
  f.notes = cmd->add_option("--notes", s.notes,
                            "free text (one line, at most " + std::to_string(rig::common::kMaxNotesChars) +
                                " characters)");
  cmd->add_option("--operator", args.operator_name, "who prepared or corrected it (audit log; default: the OS user)")
      ->check(rig::cli::single_line_text(rig::common::kMaxNameChars));
  // Decimal numbers only (input_checks.hpp): "--water 0x14" is refused, not read as 20.
  for (auto* o : {f.sand, f.silt, f.clay, f.pl, f.ll, f.water, f.dry, f.wmass, f.height, f.cd, f.ch})
    o->check(rig::cli::decimal_number());
  return f;
}

// `base` with every field a flag was given for replaced by the typed value.
Specimen overlay(Specimen out, const Specimen& typed, const SpecimenFlags& f) {
  if (f.texture->count()) out.texture = typed.texture;
  if (f.sand->count()) out.sand_pct = typed.sand_pct;
  if (f.silt->count()) out.silt_pct = typed.silt_pct;
  if (f.clay->count()) out.clay_pct = typed.clay_pct;
  if (f.pl->count()) out.plastic_limit_pct = typed.plastic_limit_pct;
  if (f.ll->count()) out.liquid_limit_pct = typed.liquid_limit_pct;
  if (f.water->count()) out.water_content_pct = typed.water_content_pct;
  if (f.dry->count()) out.dry_mass_g = typed.dry_mass_g;
  if (f.wmass->count()) out.water_mass_g = typed.water_mass_g;
  if (f.height->count()) out.height_mm = typed.height_mm;
  if (f.cd->count()) out.container.diameter_mm = typed.container.diameter_mm;
  if (f.ch->count()) out.container.height_mm = typed.container.height_mm;
  if (f.label->count()) out.label = typed.label;
  if (f.notes->count()) out.notes = typed.notes;
  return out;
}

void print_densities(const rig::db::SpecimenRecord& rec) {
  std::cout << std::fixed << std::setprecision(3) << "  dry bulk density " << rec.dry_bulk_density_g_cm3()
            << " g/cm3, wet bulk density " << rec.wet_bulk_density_g_cm3()
            << " g/cm3 (derived: masses / pi (d/2)^2 h)\n";
}

void add_specimen_add(CLI::App* spec, rig::cli::GlobalOptions& global) {
  auto args = std::make_shared<AddArgs>();
  auto* add = spec->add_subcommand("add", "Add a specimen (prints its id and derived bulk densities)");
  const SpecimenFlags f = add_specimen_flags(add, *args);
  f.water->required();
  add->callback([args, &global, f] {
    const Specimen& typed = args->s;
    Specimen out = typed;
    if (f.ref->count()) {
      out = overlay(from_reference(args->from_reference, typed.water_content_pct), typed, f);  // typed options win
    } else {
      std::string missing;
      for (auto* o : {f.texture, f.sand, f.silt, f.clay, f.pl, f.ll, f.dry, f.wmass, f.height})
        if (!o->count()) missing += " " + o->get_name();
      if (!missing.empty())
        throw std::runtime_error("specimen add: missing" + missing + " (or use --from-reference TEXTURE)");
    }
    out.texture = rig::common::normalize_texture(out.texture);
    check_flags(out, "add");
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    store.set_operator(args->operator_name);
    const rig::db::Id id = store.add_specimen(out);
    std::cout << "specimen " << id << " added: " << out.texture << ", " << out.water_content_pct << " % water"
              << (out.label.empty() ? "" : " (" + out.label + ")") << "\n";
    print_densities(*store.specimen(id));
  });
}

// "height_mm 39.5 -> 40, label '' -> B-7": what an edit changed, in the stored columns' names.
std::string changes(const rig::db::SpecimenRecord& before, const rig::db::SpecimenRecord& after,
                    const std::vector<std::string>& changed) {
  const auto b = rig::control::specimen_json(before), a = rig::control::specimen_json(after);
  std::string out;
  for (const auto& k : changed) out += (out.empty() ? "" : ", ") + k + " " + b[k].dump() + " -> " + a[k].dump();
  return out;
}

void add_specimen_edit(CLI::App* spec, rig::cli::GlobalOptions& global) {
  struct EditArgs : AddArgs {
    rig::db::Id id = 0;
  };
  auto args = std::make_shared<EditArgs>();
  auto* edit = spec->add_subcommand(
      "edit", "Correct a specimen: in place while no trial uses it, else as a new version (prints its id)");
  edit->add_option("id", args->id, "specimen id")->required();
  const SpecimenFlags f = add_specimen_flags(edit, *args);
  edit->callback([args, &global, f] {
    bool any = false;
    for (auto* o : {f.ref, f.texture, f.sand, f.silt, f.clay, f.pl, f.ll, f.water, f.dry, f.wmass, f.height, f.cd, f.ch,
                    f.label, f.notes})
      any = any || o->count() > 0;
    if (!any) throw CLI::ValidationError("specimen edit: nothing to change: give the flags of `rig specimen add` to change");
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global));
    store.set_operator(args->operator_name);
    const auto cur = store.specimen(args->id);
    if (!cur) throw std::runtime_error("no specimen " + std::to_string(args->id) + " (see `rig specimen list`)");
    Specimen base = cur->specimen;
    if (f.ref->count()) {
      base = from_reference(args->from_reference, f.water->count() ? args->s.water_content_pct
                                                                    : cur->specimen.water_content_pct);
      base.label = cur->specimen.label;
    }
    Specimen out = overlay(base, args->s, f);
    out.texture = rig::common::normalize_texture(out.texture);
    check_flags(out, "edit");
    const auto e = store.edit_specimen(args->id, out);
    using Kind = rig::db::SpecimenEdit::Kind;
    if (e.kind == Kind::unchanged) {
      std::cout << "specimen " << args->id << " unchanged: the values given are the stored ones\n";
      return;
    }
    const auto rec = store.specimen(e.id);
    if (e.kind == Kind::in_place) {
      std::cout << "specimen " << e.id << " edited in place (no trial uses it): " << changes(*cur, *rec, e.changed)
                << "\n";
    } else {
      std::string used;
      for (const auto& t : store.list_trials())
        if (t.specimen_id == args->id) used += (used.empty() ? "" : ", ") + std::to_string(t.id);
      std::cout << "specimen " << e.id << " added, superseding specimen " << args->id << ": "
                << changes(*cur, *rec, e.changed) << "\n  specimen " << args->id << " stays as trial(s) " << used
                << " used it; run the next trials on specimen " << e.id << "\n";
    }
    print_densities(*rec);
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
      for (const auto& r : all) j.push_back(rig::control::specimen_json(r));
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
           << r.wet_bulk_density_g_cm3() << std::setprecision(1) << std::setw(10) << s.height_mm
           << rig::cli::shown(s.label);
      if (r.supersedes_id) line << (s.label.empty() ? "" : " ") << "(supersedes " << *r.supersedes_id << ")";
      if (r.superseded_by_id) line << (s.label.empty() ? "" : " ") << "(superseded by " << *r.superseded_by_id << ")";
      std::cout << line.str() << "\n";
    }
  });
}

std::string number(double v, const char* unit) {
  std::ostringstream os;
  os << v << " " << unit;
  return os.str();
}
std::string density(double v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << v << " g/cm3";
  return os.str();
}

// What a technician reads: one "key: value" line per property, stored text escaped.
void print_specimen(const rig::db::SpecimenRecord& r) {
  using rig::cli::shown;
  const auto& s = r.specimen;
  std::ostringstream tex;
  tex << s.sand_pct << " / " << s.silt_pct << " / " << s.clay_pct << " %";
  std::ostringstream container;
  container << s.container.diameter_mm << " mm diameter, " << s.container.height_mm << " mm high";
  rig::cli::Fields f{{"label", s.label.empty() ? "-" : shown(s.label)},
                     {"texture", shown(s.texture)},
                     {"sand / silt / clay", tex.str()},
                     {"plastic limit", number(s.plastic_limit_pct, "%")},
                     {"liquid limit", number(s.liquid_limit_pct, "%")},
                     {"plasticity index", number(s.plasticity_index_pct(), "%")},
                     {"water content", number(s.water_content_pct, "% (dry basis)")},
                     {"dry mass", number(s.dry_mass_g, "g")},
                     {"water mass", number(s.water_mass_g, "g")},
                     {"container", container.str()},
                     {"height", number(s.height_mm, "mm")},
                     {"dry bulk density", density(r.dry_bulk_density_g_cm3())},
                     {"wet bulk density", density(r.wet_bulk_density_g_cm3())},
                     {"notes", s.notes.empty() ? "-" : shown(s.notes)},
                     {"created", shown(r.created_at)}};
  if (r.supersedes_id) f.emplace_back("supersedes", "specimen " + std::to_string(*r.supersedes_id));
  if (r.superseded_by_id)
    f.emplace_back("superseded by", "specimen " + std::to_string(*r.superseded_by_id) + " (run new trials on that one)");
  std::cout << "specimen " << r.id << "\n";
  rig::cli::print_fields(std::cout, f);
}

void add_specimen_show(CLI::App* spec, rig::cli::GlobalOptions& global) {
  struct ShowArgs {
    rig::db::Id id = 0;
    bool json = false;
  };
  auto a = std::make_shared<ShowArgs>();
  auto* show = spec->add_subcommand("show", "Show one specimen: its properties and derived densities");
  show->add_option("id", a->id, "specimen id")->required();
  show->add_flag("--json", a->json, "as JSON");
  show->callback([a, &global] {
    auto store = rig::db::Store::open(rig::cli::resolve_db_path(global), rig::db::OpenMode::read_only);
    const auto r = store.specimen(a->id);
    if (!r) throw std::runtime_error("no specimen " + std::to_string(a->id) + " (see `rig specimen list`)");
    if (a->json) std::cout << rig::control::specimen_json(*r).dump(2) << "\n";
    else print_specimen(*r);
  });
}

void add_specimen_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* spec = app.add_subcommand("specimen", "Soil specimens");
  spec->require_subcommand(1);
  add_specimen_add(spec, global);
  add_specimen_edit(spec, global);
  add_specimen_list(spec, global);
  add_specimen_show(spec, global);
}

const bool registered = rig::cli::register_group("specimen", &add_specimen_commands);

}  // namespace
