// Trial export: data CSV + metadata CSV (see export.hpp for the layout and why).
#include "rig/db/export.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "rig/common/alignment.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/time.hpp"

namespace rig::db {

std::string meta_path_for(const std::string& data_csv) {
  const std::string ext = ".csv";
  if (data_csv.size() > ext.size() && data_csv.compare(data_csv.size() - ext.size(), ext.size(), ext) == 0)
    return data_csv.substr(0, data_csv.size() - ext.size()) + ".meta.csv";
  return data_csv + ".meta.csv";
}

namespace {
std::ofstream open_out(const std::string& path) {
  // Like the database: a missing export directory is created.
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return os;
}
void close_out(std::ofstream& os, const std::string& path) {
  os.flush();
  if (!os) throw std::runtime_error("error writing " + path);
}
std::string num(double v, int precision = 6) { return common::csv_number(v, precision); }

// One row per force sample: time from contact, depth below contact (from the stand travel
// at that instant), the indicator flags, and the phase the runner was in.
std::size_t write_data_csv(const common::RawTrialData& raw, double contact, const std::string& path) {
  auto os = open_out(path);
  common::CsvWriter w(os);
  w.row({"t_s", "displacement_mm", "force_n", "phase", "wall_time_iso8601", "travel_mm", "stable",
         "overload", "net", "seq", "mono_ns"});
  std::size_t ev = 0, rows = 0;
  std::string phase;
  for (std::size_t i = 0; i < raw.force.size(); ++i) {
    const auto& f = raw.force[i];
    while (ev < raw.phases.size() && raw.phases[ev].mono_ns <= f.mono_ns)
      phase = std::string(common::to_string(raw.phases[ev++].phase));
    const double travel = common::travel_at(raw.position, f.mono_ns);
    w.row({num(static_cast<double>(f.mono_ns - raw.t0_mono_ns) * 1e-9, 9), num(contact - travel, 6),
           num(f.force_n, 6), phase, common::iso8601_utc_from_ns(f.wall_ns), num(travel, 6),
           f.stable ? "1" : "0", f.overload ? "1" : "0", f.net ? "1" : "0", std::to_string(i),
           std::to_string(f.mono_ns)});
    ++rows;
  }
  close_out(os, path);
  return rows;
}

// key,value rows: the trial, its specimen and method, and the results recomputed from
// the raw samples.
void write_meta_csv(Store& store, const TrialRecord& t, const common::TrialResults& results,
                    const ExportPaths& out) {
  auto os = open_out(out.meta_csv);
  common::CsvWriter w(os);
  w.row({"key", "value"});
  auto kv = [&](const std::string& k, const std::string& v) { w.row({k, v}); };
  kv("data_file", out.data_csv);
  kv("trial_id", std::to_string(t.id));
  kv("status", std::string(to_string(t.status)));
  kv("abort_reason", t.abort_reason);
  kv("started_iso8601", t.started_at);
  kv("ended_iso8601", t.ended_at);
  kv("operator", t.operator_name);
  kv("os_user", t.os_user);
  kv("build_id", t.build_id);
  kv("instrument_settings_json", t.instrument_settings_json);
  kv("contact_travel_mm", t.contact_travel_mm ? num(*t.contact_travel_mm) : "");
  kv("t0_mono_ns", t.t0_mono_ns ? std::to_string(*t.t0_mono_ns) : "");
  kv("n_force_samples", std::to_string(t.n_force));
  kv("n_position_samples", std::to_string(t.n_position));
  kv("n_phase_events", std::to_string(t.n_phase));
  if (auto s = store.specimen(t.specimen_id)) {
    const auto& sp = s->specimen;
    kv("specimen_id", std::to_string(s->id));
    kv("specimen_label", sp.label);
    kv("texture", sp.texture);
    kv("sand_pct", num(sp.sand_pct));
    kv("silt_pct", num(sp.silt_pct));
    kv("clay_pct", num(sp.clay_pct));
    kv("plastic_limit_pct", num(sp.plastic_limit_pct));
    kv("liquid_limit_pct", num(sp.liquid_limit_pct));
    kv("water_content_pct", num(sp.water_content_pct));
    kv("dry_mass_g", num(sp.dry_mass_g));
    kv("water_mass_g", num(sp.water_mass_g));
    kv("container_diameter_mm", num(sp.container.diameter_mm));
    kv("container_height_mm", num(sp.container.height_mm));
    kv("height_mm", num(sp.height_mm));
    kv("dry_bulk_density_g_cm3", num(s->dry_bulk_density_g_cm3(), 4));
    kv("wet_bulk_density_g_cm3", num(s->wet_bulk_density_g_cm3(), 4));
    kv("specimen_notes", sp.notes);
  }
  if (auto m = store.method(t.method_id)) {
    kv("method", m->method.name);
    kv("method_version", std::to_string(m->method.version));
    kv("penetration_speed_mm_min", num(m->method.penetration_speed_mm_min));
    kv("extraction_speed_mm_min", num(m->method.extraction_speed_mm_min));
    kv("penetration_depth_mm", num(m->method.penetration_depth_mm));
    kv("method_json", m->json);
  }
  kv("results_algorithm_version", std::to_string(kResultsAlgorithmVersion));
  kv("compressive_n", num(results.compressive_n));
  kv("compressive_at_mm", num(results.compressive_at_mm));
  kv("adhesive_n", num(results.adhesive_n));
  kv("adhesive_at_mm", num(results.adhesive_at_mm));
  kv("penetration_work_j", num(results.penetration_work_j));
  kv("extraction_work_j", num(results.extraction_work_j));
  kv("exported_iso8601", common::iso8601_utc_from_ns(common::unix_ns_now()));
  kv("columns", "t_s: s from contact; displacement_mm: depth below contact; force_n: compression +; "
                "travel_mm: stand travel (up +); stable/overload/net: indicator flags 0/1");
  close_out(os, out.meta_csv);
}

}  // namespace

ExportPaths export_trial_csv(Store& store, Id trial, const std::string& data_csv) {
  const auto t = store.trial(trial);
  if (!t) throw StoreError("no trial " + std::to_string(trial));
  const auto raw = store.load_raw(trial);
  const auto results = common::analyse(common::align(raw));
  ExportPaths out{data_csv, meta_path_for(data_csv), 0};

  out.rows = write_data_csv(raw, t->contact_travel_mm.value_or(raw.contact_travel_mm), out.data_csv);
  write_meta_csv(store, *t, results, out);

  if (!store.database().read_only()) {
    nlohmann::json d = {{"trial_id", trial}, {"data_csv", out.data_csv}, {"meta_csv", out.meta_csv},
                        {"rows", out.rows}};
    store.audit("export.written", d.dump(), trial);
  }
  return out;
}

}  // namespace rig::db
