// rig trials | show | export | series | audit: offline reading of the trial database
// (db/README.md). They open the database read-only, except `export`, which records the
// export in the audit log. A value that was not measured (the peak of a phase that did
// not happen, the SD of one replicate) is null in JSON and "–" in text, never 0.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_registry.hpp"
#include "field_text.hpp"
#include "rig/control/records_json.hpp"
#include "rig/db/export.hpp"
#include "rig/db/store.hpp"

namespace {

using json = nlohmann::ordered_json;
using rig::db::Id;
using rig::db::Store;
using rig::cli::shown;

Store open_ro(const rig::cli::GlobalOptions& g) {
  return Store::open(rig::cli::resolve_db_path(g), rig::db::OpenMode::read_only);
}

json nullable(bool present, double v) { return present ? json(v) : json(nullptr); }

// Stored text, escaped: a reason typed before input was checked cannot forge a line.
std::string exclusion_text(const json& x) {
  return "excluded: " + shown(x["reason"].get<std::string>()) + ", by " + shown(x["by"].get<std::string>()) + ", " +
         shown(x["at"].get<std::string>());
}

// Left-aligned in `width` columns, counting characters rather than bytes (std::setw counts
// bytes, and "–" is three of them in UTF-8).
std::string cell(const std::string& s, std::size_t width) {
  std::size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80;
  return chars >= width ? s : s + std::string(width - chars, ' ');
}

std::string fmt(const json& v, int precision = 3) {
  if (v.is_null()) return "–";
  std::ostringstream os;
  os << std::fixed << std::setprecision(precision) << v.get<double>();
  return os.str();
}

// instrument_settings_json as "section: key value, key value" lines (one per instrument).
void add_settings_fields(rig::cli::Fields& f, const std::string& settings_json) {
  const json s = json::parse(settings_json, nullptr, false);
  if (!s.is_object()) {
    f.emplace_back("settings", shown(settings_json));
    return;
  }
  for (const auto& [section, values] : s.items()) {
    if (!values.is_object()) {
      f.emplace_back(section, shown(values.dump()));
      continue;
    }
    std::string line;
    for (const auto& [k, v] : values.items())
      line += (line.empty() ? "" : ", ") + k + " " + (v.is_string() ? v.get<std::string>() : v.dump());
    f.emplace_back(section, shown(line));
  }
}

// `rig show`'s text: a headline, then one aligned "key: value" line per property.
void print_trial(const rig::db::TrialRecord& t, const json& j) {
  std::cout << "trial " << t.id << ": " << j["status"].get<std::string>();
  if (!t.abort_reason.empty()) std::cout << " (reason: " << shown(t.abort_reason) << ")";
  if (j["excluded"].get<bool>()) std::cout << ", " << exclusion_text(j["exclusion"]);
  std::cout << "\n";
  std::ostringstream water;
  water << t.water_content_pct;
  rig::cli::Fields f{
      {"specimen", std::to_string(t.specimen_id) + (t.specimen_label.empty() ? "" : " " + shown(t.specimen_label)) +
                       " (" + shown(t.texture) + ", " + water.str() + " % water)"},
      {"method", shown(t.method_name) + " v" + std::to_string(t.method_version)},
      {"started", shown(t.started_at)},
      {"ended", t.ended_at.empty() ? "-" : shown(t.ended_at)},
      {"operator", (t.operator_name.empty() ? "-" : shown(t.operator_name)) + " (OS user " + shown(t.os_user) + ")"},
      {"started by", t.caller.uid >= 0 ? shown(t.caller.user) + " (uid " + std::to_string(t.caller.uid) + ")" : "-"},
      {"build", shown(t.build_id)},
      {"contact", t.contact_travel_mm ? fmt(json(*t.contact_travel_mm)) + " mm stand travel" : "-"},
      {"samples", std::to_string(t.n_force) + " force, " + std::to_string(t.n_position) + " position, " +
                      std::to_string(t.n_phase) + " phase events"},
      {"results", "compressive " + fmt(j["compressive_n"]) + " N at " + fmt(j["compressive_at_mm"]) + " mm, adhesive " +
                      fmt(j["adhesive_n"]) + " N at " + fmt(j["adhesive_at_mm"]) + " mm"},
      {"work", "penetration " + fmt(j["penetration_work_j"], 4) + " J, extraction " + fmt(j["extraction_work_j"], 4) +
                   " J" + (j["results_stored"].get<bool>() ? "" : " (computed now)")}};
  add_settings_fields(f, t.instrument_settings_json);
  rig::cli::print_fields(std::cout, f);
}

void add_trials_command(CLI::App& app, rig::cli::GlobalOptions& global) {
  // rig trials [--json]
  auto trials_json = std::make_shared<bool>(false);
  auto* trials = app.add_subcommand("trials", "List the trials (id, status, specimen, method, samples, peaks)");
  trials->add_flag("--json", *trials_json, "JSON array, one object per trial");
  trials->callback([trials_json, &global] {
    auto store = open_ro(global);
    const json all = rig::control::trials_json(store);
    if (*trials_json) {
      std::cout << all.dump(2) << "\n";
      return;
    }
    std::cout << std::left << std::setw(6) << "id" << std::setw(11) << "status" << std::setw(10) << "specimen"
              << std::setw(18) << "method" << std::setw(9) << "samples" << std::setw(15) << "compressive_N"
              << std::setw(13) << "adhesive_N" << "started\n";
    for (const auto& j : all) {
      std::ostringstream line;
      line << std::left << std::setw(6) << j["id"].get<Id>() << std::setw(11) << j["status"].get<std::string>()
           << std::setw(10) << j["specimen_id"].get<Id>() << std::setw(18)
           << (shown(j["method"].get<std::string>()) + " v" + std::to_string(j["method_version"].get<int>()))
           << std::setw(9) << j["sample_count"].get<std::int64_t>() << cell(fmt(j["compressive_n"]), 15)
           << cell(fmt(j["adhesive_n"]), 13) << shown(j["started_at"].get<std::string>());
      if (j["excluded"].get<bool>()) line << "  " << exclusion_text(j["exclusion"]);
      std::cout << line.str() << "\n";
    }
  });
}

void add_show_command(CLI::App& app, rig::cli::GlobalOptions& global) {
  // rig show TRIAL [--json]
  struct ShowArgs {
    Id id = 0;
    bool json = false;
  };
  auto sa = std::make_shared<ShowArgs>();
  auto* show = app.add_subcommand("show", "Show one trial: metadata, abort reason, results, sample counts");
  show->add_option("trial", sa->id, "trial id")->required();
  show->add_flag("--json", sa->json, "as JSON");
  show->callback([sa, &global] {
    auto store = open_ro(global);
    const auto t = store.trial(sa->id);
    if (!t) throw std::runtime_error("no trial " + std::to_string(sa->id) + " (see `rig trials`)");
    json j = rig::control::trial_json(store, *t);
    j["instrument_settings"] = json::parse(t->instrument_settings_json, nullptr, false);
    if (auto sp = store.specimen(t->specimen_id)) j["specimen_detail"] = rig::control::specimen_json(*sp);
    if (auto m = store.method(t->method_id)) j["method_detail"] = rig::control::method_json(m->method);
    if (sa->json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    print_trial(*t, j);
  });
}

void add_export_command(CLI::App& app, rig::cli::GlobalOptions& global) {
  // rig export TRIAL --csv FILE|- [--meta FILE] [--force]
  struct ExportArgs {
    Id id = 0;
    std::string csv, meta;
    bool force = false;
  };
  auto ea = std::make_shared<ExportArgs>();
  auto* exp = app.add_subcommand("export", "Export a trial: FILE (one row per force sample) + FILE.meta.csv");
  exp->add_option("trial", ea->id, "trial id")->required();
  exp->add_option("--csv", ea->csv,
                  "data file (RFC 4180) in an existing folder; metadata goes to <name>.meta.csv beside it. "
                  "'-': the samples to standard output, the metadata only with --meta")
      ->required();
  exp->add_option("--meta", ea->meta, "metadata file (key,value CSV) instead of <name>.meta.csv");
  exp->add_flag("--force", ea->force, "replace existing export files (never the database, never through a symlink)");
  exp->callback([ea, &global] {
    auto store = Store::open(rig::cli::resolve_db_path(global));  // read-write: the export is audited
    const rig::db::ExportOptions options{.force = ea->force, .meta_csv = ea->meta};
    if (ea->csv == "-") {
      // stdout carries the table alone, so a pipe into a spreadsheet or pandas reads it as is.
      const auto out = rig::db::export_trial_csv(store, ea->id, std::cout, options);
      std::cerr << "trial " << ea->id << ": " << out.rows << " rows -> standard output\n"
                << (out.meta_csv.empty() ? std::string("metadata not written (add --meta FILE to have it)")
                                         : "metadata -> " + out.meta_csv)
                << "\n";
      return;
    }
    const auto out = rig::db::export_trial_csv(store, ea->id, ea->csv, options);
    std::cout << "trial " << ea->id << ": " << out.rows << " rows -> " << out.data_csv << "\n"
              << "metadata -> " << out.meta_csv << "\n";
  });
}

void add_series_command(CLI::App& app, rig::cli::GlobalOptions& global) {
  // rig series [--json]
  auto series_json = std::make_shared<bool>(false);
  auto* series = app.add_subcommand("series", "Replicate series per condition: n, mean, SD, CV of the peaks");
  series->add_flag("--json", *series_json, "as JSON");
  series->callback([series_json, &global] {
    auto store = open_ro(global);
    json all = json::array();
    for (const auto& s : store.replicate_series()) {
      // n = 1 has no spread: SD and CV are not 0, they are not there.
      auto stats = [](const rig::common::Summary& x) {
        const bool any = x.n > 0, spread = x.n > 1;
        return json{{"n", x.n},
                    {"mean", nullable(any, x.mean)},
                    {"sd", nullable(spread, x.sd)},
                    {"cv_pct", nullable(spread && x.mean != 0.0, x.cv_pct)},
                    {"min", nullable(any, x.min)},
                    {"max", nullable(any, x.max)}};
      };
      all.push_back({{"texture", s.key.texture},
                     {"water_content_pct", s.key.water_content_pct},
                     {"method", s.key.method_name},
                     {"method_version", s.key.method_version},
                     {"penetration_speed_mm_min", s.key.penetration_speed_mm_min},
                     {"trials", s.trial_ids},
                     {"excluded_trials", s.excluded_trial_ids},
                     {"compressive_n", stats(s.compressive_n)},
                     {"adhesive_n", stats(s.adhesive_n)}});
    }
    if (*series_json) {
      std::cout << all.dump(2) << "\n";
      return;
    }
    std::cout << std::left << std::setw(18) << "texture" << std::setw(9) << "water_%" << std::setw(16) << "method"
              << std::setw(4) << "n" << std::setw(26) << "compressive_N mean+-SD" << std::setw(8) << "CV_%"
              << std::setw(24) << "adhesive_N mean+-SD" << "CV_%\n";
    for (const auto& s : all) {
      const auto& c = s["compressive_n"];
      const auto& a = s["adhesive_n"];
      std::ostringstream line;
      line << std::left << std::setw(18) << shown(s["texture"].get<std::string>()) << std::setw(9)
           << s["water_content_pct"].get<double>() << std::setw(16) << shown(s["method"].get<std::string>()) << std::setw(4)
           << s["trials"].size() << cell(fmt(c["mean"]) + " +- " + fmt(c["sd"]), 26) << cell(fmt(c["cv_pct"], 1), 8)
           << cell(fmt(a["mean"]) + " +- " + fmt(a["sd"]), 24) << fmt(a["cv_pct"], 1);
      std::cout << line.str() << "\n";
    }
    // Excluded trials are named, so the table is never silently smaller than the lab book.
    for (const auto& t : store.list_trials())
      if (t.exclusion)
        std::cout << "trial " << t.id << " (" << shown(t.texture) << ", " << t.water_content_pct << " % water, "
                  << shown(t.method_name) << " v" << t.method_version << ") "
                  << exclusion_text(rig::control::exclusion_json(t)) << "\n";
  });
}

void add_audit_command(CLI::App& app, rig::cli::GlobalOptions& global) {
  // rig audit [--limit N] [--json]
  struct AuditArgs {
    std::size_t limit = 50;
    bool json = false;
  };
  auto aa = std::make_shared<AuditArgs>();
  auto* audit = app.add_subcommand("audit", "The audit log: who did what and when");
  audit->add_option("--limit", aa->limit, "newest N entries (0 = all)")->capture_default_str();
  audit->add_flag("--json", aa->json, "as JSON");
  audit->callback([aa, &global] {
    auto store = open_ro(global);
    json all = json::array();
    for (const auto& e : store.audit_log(aa->limit))
      all.push_back({{"id", e.id},
                     {"at", e.at},
                     {"operator", e.operator_name},
                     {"os_user", e.os_user},
                     {"caller_uid", e.caller.uid >= 0 ? json(e.caller.uid) : json(nullptr)},
                     {"caller_user", e.caller.user},
                     {"action", e.action},
                     {"trial_id", e.trial_id ? json(*e.trial_id) : json(nullptr)},
                     {"details", json::parse(e.details_json, nullptr, false)}});
    if (aa->json) {
      std::cout << all.dump(2) << "\n";
      return;
    }
    for (const auto& e : all) {
      const std::string op = e["operator"].get<std::string>();
      // Stored text escaped (field_text.hpp); the details' JSON escapes C0 itself, not C1.
      std::cout << shown(e["at"].get<std::string>()) << "  " << std::left << std::setw(12)
                << shown(op.empty() ? e["os_user"].get<std::string>() : op) << std::setw(12)
                << shown(e["caller_user"].get<std::string>()) << std::setw(22)
                << shown(e["action"].get<std::string>()) << shown(e["details"].dump()) << "\n";
    }
  });
}

void add_trial_commands(CLI::App& app, rig::cli::GlobalOptions& global) {
  add_trials_command(app, global);
  add_show_command(app, global);
  add_export_command(app, global);
  add_series_command(app, global);
  add_audit_command(app, global);
}

const bool registered = rig::cli::register_group("trials", &add_trial_commands);

}  // namespace
