// rig method list|show|add|copy: the built-in protocols (paper §2.3) and the custom methods
// stored, version by version, in the database.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_registry.hpp"
#include "input_checks.hpp"
#include "rig/common/method.hpp"
#include "rig/common/text.hpp"
#include "rig/control/records_json.hpp"
#include "rig/db/store.hpp"

namespace {

using rig::common::TestMethod;
namespace fs = std::filesystem;

// One row of `rig method list`: a built-in or a stored version, and how many trials used it.
struct Listed {
  TestMethod method;
  bool builtin = false;
  std::int64_t trials = 0;
};

// Built-ins first, then the stored versions; a built-in a trial stored (ensure_method)
// stays one row, with its trials. No database yet: the built-ins only.
std::vector<Listed> all_methods(const std::string& db_path) {
  std::vector<Listed> out;
  for (const auto& m : rig::common::builtin_methods()) out.push_back({m, true, 0});
  if (!fs::exists(db_path)) return out;
  auto store = rig::db::Store::open(db_path, rig::db::OpenMode::read_only);
  for (const auto& rec : store.list_methods()) {
    const auto trials = store.trial_count_of_method(rec.id);
    auto it = std::find_if(out.begin(), out.end(), [&](const Listed& l) {
      return l.builtin && l.method.name == rec.method.name && l.method.version == rec.method.version;
    });
    if (it != out.end()) it->trials = trials;
    else out.push_back({rec.method, false, trials});
  }
  return out;
}

// NAME (a built-in, else the latest stored version) or NAME@V.
TestMethod resolve(const std::string& text, const std::string& db_path) {
  const auto ref = rig::common::parse_method_ref(text);
  if (auto m = rig::common::find_builtin_method(ref.name)) {
    if (ref.version && *ref.version != m->version)
      throw std::runtime_error("built-in method '" + ref.name + "' has only version " + std::to_string(m->version));
    return *m;
  }
  if (fs::exists(db_path)) {
    auto store = rig::db::Store::open(db_path, rig::db::OpenMode::read_only);
    if (auto rec = store.find_method(ref.name, ref.version)) return rec->method;
  }
  throw std::runtime_error("no method '" + text + "' (see `rig method list`)");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A method file by its extension; a bad key or value is a usage error (exit 2).
TestMethod read_method_file(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  const std::string text = read_text(path);
  try {
    if (ext == ".toml") return rig::common::method_from_toml(text);
    if (ext == ".json") return rig::common::method_from_json(text);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(path + ": " + e.what());
  }
  throw CLI::ValidationError(path + ": expected a .toml or .json method file");
}

// Stores m as a new version of its name (or says it is unchanged), as `rig specimen add`
// does: written directly, audited with the caller (README, "Who may write the database").
void store_method(const TestMethod& m, const std::string& db_path, const std::string& operator_name) {
  // The description is printed by `rig method show` and in reports: one line of text.
  if (auto p = rig::common::text_problem(m.description, rig::common::kMaxNotesChars))
    throw CLI::ValidationError("method " + m.name + ": description: " + *p);
  auto store = rig::db::Store::open(db_path);
  store.set_operator(operator_name);
  const auto added = store.add_method_version(m);
  const auto& r = added.record;
  if (!added.created) {
    std::cout << "method " << r.method.name << " unchanged: same content as v" << r.method.version << " (id " << r.id
              << "), no new version\n";
    return;
  }
  const auto& s = r.method;
  std::cout << "method " << s.name << " v" << s.version << " added (id " << r.id << "): penetration "
            << s.penetration_speed_mm_min << " mm/min to " << s.penetration_depth_mm << " mm, hold " << s.hold_s
            << " s, extraction " << s.extraction_speed_mm_min << " mm/min; needs " << std::fixed
            << std::setprecision(1) << s.required_sample_rate_hz() << " frames/s\n";
}

void add_method_add(CLI::App* method, rig::cli::GlobalOptions& global) {
  struct Args {
    std::string file, operator_name;
  };
  auto a = std::make_shared<Args>();
  auto* add = method->add_subcommand("add", "Add a custom method from a TOML or JSON file (a new name, or a new version)");
  add->add_option("file", a->file, "FILE.toml or FILE.json (keys: rig method show paper-500)")->required();
  add->add_option("--operator", a->operator_name, "who adds it (audit log; default: the OS user)")
      ->check(rig::cli::single_line_text(rig::common::kMaxNameChars));
  add->callback([a, &global] {
    store_method(read_method_file(a->file), rig::cli::resolve_db_path(global), a->operator_name);
  });
}

// The copy's description says where it came from unless --set description=... is given.
TestMethod copy_with_settings(const TestMethod& source, const std::string& name, const std::vector<std::string>& sets) {
  TestMethod m = source;
  m.name = name;
  std::vector<std::pair<std::string, std::string>> settings;
  std::string changed;
  bool own_description = false;
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw CLI::ValidationError("--set " + kv + ": expected key=value");
    settings.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    if (settings.back().first == "description") own_description = true;
    else changed += (changed.empty() ? "" : ", ") + kv;
  }
  if (!own_description)
    m.description = "copy of " + source.name + " v" + std::to_string(source.version) +
                    (changed.empty() ? "" : " with " + changed);
  try {
    return rig::common::with_settings(m, settings);  // also validates the new name
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
}

void add_method_copy(CLI::App* method, rig::cli::GlobalOptions& global) {
  struct Args {
    std::string source, name, operator_name;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  auto* copy = method->add_subcommand("copy", "Store a copy of a method under a new name, with changed keys");
  copy->add_option("source", a->source, "NAME or NAME@VERSION (rig method list)")->required();
  copy->add_option("name", a->name, "the new method's name")->required();
  copy->add_option("--set", a->sets, "key=value, e.g. penetration_speed_mm_min=100 (repeatable)");
  copy->add_option("--operator", a->operator_name, "who adds it (audit log; default: the OS user)")
      ->check(rig::cli::single_line_text(rig::common::kMaxNameChars));
  copy->callback([a, &global] {
    const std::string db = rig::cli::resolve_db_path(global);
    store_method(copy_with_settings(resolve(a->source, db), a->name, a->sets), db, a->operator_name);
  });
}

nlohmann::ordered_json listed_json(const Listed& l) {
  nlohmann::ordered_json j = rig::control::method_json(l.method);
  j["builtin"] = l.builtin;
  j["trials"] = l.trials;
  return j;
}

void add_method_list(CLI::App* method, rig::cli::GlobalOptions& global) {
  auto as_json = std::make_shared<bool>(false);
  auto* list = method->add_subcommand("list", "List the built-in and stored methods (every version)");
  list->add_flag("--json", *as_json, "JSON array (every key of each method, builtin, trials)");
  list->callback([as_json, &global] {
    const auto all = all_methods(rig::cli::resolve_db_path(global));
    if (*as_json) {
      nlohmann::ordered_json j = nlohmann::ordered_json::array();
      for (const auto& l : all) j.push_back(listed_json(l));
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << std::left << std::setw(16) << "name" << std::setw(5) << "ver" << std::setw(11) << "pen_mm/min"
              << std::setw(9) << "depth_mm" << std::setw(8) << "hold_s" << std::setw(11) << "ext_mm/min"
              << std::setw(8) << "trials" << "origin\n";
    for (const auto& l : all) {
      const auto& m = l.method;
      std::cout << std::left << std::setw(16) << m.name << std::setw(5) << m.version << std::setw(11)
                << m.penetration_speed_mm_min << std::setw(9) << m.penetration_depth_mm << std::setw(8) << m.hold_s
                << std::setw(11) << m.extraction_speed_mm_min << std::setw(8) << l.trials
                << (l.builtin ? "built-in" : "stored") << "\n";
    }
  });
}

void add_method_show(CLI::App* method, rig::cli::GlobalOptions& global) {
  struct Args {
    std::string name;
    bool json = false, toml = false;
  };
  auto a = std::make_shared<Args>();
  auto* show = method->add_subcommand("show", "Print one method as TOML (default, for rig method add) or JSON");
  show->add_option("name", a->name, "NAME (the latest version) or NAME@VERSION")->required();
  auto* j = show->add_flag("--json", a->json, "JSON");
  show->add_flag("--toml", a->toml, "TOML (the default)")->excludes(j);
  show->callback([a, &global] {
    const auto m = resolve(a->name, rig::cli::resolve_db_path(global));
    if (a->json) std::cout << rig::control::method_json(m).dump(2) << "\n";
    else std::cout << rig::common::to_toml(m);
  });
}

void add_method_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  auto* method = app.add_subcommand("method", "Test methods (protocols): built-in and custom");
  method->require_subcommand(1);
  add_method_list(method, global);
  add_method_show(method, global);
  add_method_add(method, global);
  add_method_copy(method, global);
}

const bool registered = rig::cli::register_group("method", &add_method_commands);

}  // namespace
