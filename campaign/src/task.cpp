#include "rig/campaign/task.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rig/campaign/atomic_file.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/specimen_json.hpp"

namespace rig::campaign {
namespace {

using nlohmann::json;
constexpr int kFormatVersion = 1;

// nlohmann writes NaN (a peak that did not happen) as null: read it back as NaN.
double number(const json& j, const char* key) {
  const auto& v = j.at(key);
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

// The specimen's fields (common::specimen_fields_json), as a plain (key-sorted) object: the
// task's hash is taken over its dump.
json specimen_json(const common::Specimen& s) { return json::parse(common::specimen_fields_json(s).dump()); }

common::Specimen specimen_from(const json& j) { return common::specimen_from_fields_json(j); }

json curve_json(const common::Curve& c) {
  json t = json::array(), d = json::array(), f = json::array(), p = json::array();
  for (const auto& s : c) {
    t.push_back(s.t_s);
    d.push_back(s.displacement_mm);
    f.push_back(s.force_n);
    p.push_back(std::string(common::to_string(s.phase)));
  }
  return {{"t_s", t}, {"displacement_mm", d}, {"force_n", f}, {"phase", p}};
}

common::Curve curve_from(const json& j) {
  const auto& t = j.at("t_s");
  const auto& d = j.at("displacement_mm");
  const auto& f = j.at("force_n");
  const auto& p = j.at("phase");
  if (d.size() != t.size() || f.size() != t.size() || p.size() != t.size())
    throw std::runtime_error("curve columns of different lengths");
  common::Curve c(t.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto phase = common::phase_from_string(p[i].get<std::string>());
    if (!phase) throw std::runtime_error("unknown phase '" + p[i].get<std::string>() + "'");
    c[i] = {t[i].get<double>(), d[i].get<double>(), f[i].get<double>(), *phase};
  }
  return c;
}

json peaks_json(const common::TrialResults& r) {
  return {{"n_samples", r.n_samples},           {"has_penetration", r.has_penetration},
          {"has_extraction", r.has_extraction}, {"compressive_n", r.compressive_n},
          {"compressive_at_mm", r.compressive_at_mm}, {"adhesive_n", r.adhesive_n},
          {"adhesive_at_mm", r.adhesive_at_mm}, {"penetration_work_j", r.penetration_work_j},
          {"extraction_work_j", r.extraction_work_j}};
}

common::TrialResults peaks_from(const json& j) {
  common::TrialResults r;
  r.n_samples = j.at("n_samples").get<std::size_t>();
  r.has_penetration = j.at("has_penetration").get<bool>();
  r.has_extraction = j.at("has_extraction").get<bool>();
  r.compressive_n = number(j, "compressive_n");
  r.compressive_at_mm = number(j, "compressive_at_mm");
  r.adhesive_n = number(j, "adhesive_n");
  r.adhesive_at_mm = number(j, "adhesive_at_mm");
  r.penetration_work_j = number(j, "penetration_work_j");
  r.extraction_work_j = number(j, "extraction_work_j");
  return r;
}

// The bed's figures (its particle state stays with the worker).
json bed_json(const sim::Bed& b) {
  return {{"seed", b.seed},
          {"particle_count", b.particle_count},
          {"particle_radius_m", b.particle_radius_m},
          {"particle_density_kg_m3", b.particle_density_kg_m3},
          {"particle_mass_kg", b.particle_mass_kg},
          {"height_mm", b.height_mm},
          {"target_height_mm", b.target_height_mm},
          {"bulk_density_g_cm3", b.bulk_density_g_cm3},
          {"target_bulk_density_g_cm3", b.target_bulk_density_g_cm3},
          {"bulk_density_error_pct", b.bulk_density_error_pct},
          {"container_diameter_mm", b.container_diameter_mm},
          {"container_height_mm", b.container_height_mm},
          {"settle_time_s", b.settle_time_s},
          {"dt_s", b.dt_s},
          {"wall_s", b.wall_s},
          {"metadata_json", b.metadata_json}};
}

sim::Bed bed_from(const json& j) {
  sim::Bed b;
  b.seed = j.at("seed").get<std::uint64_t>();
  b.particle_count = j.at("particle_count").get<std::size_t>();
  b.particle_radius_m = number(j, "particle_radius_m");
  b.particle_density_kg_m3 = number(j, "particle_density_kg_m3");
  b.particle_mass_kg = number(j, "particle_mass_kg");
  b.height_mm = number(j, "height_mm");
  b.target_height_mm = number(j, "target_height_mm");
  b.bulk_density_g_cm3 = number(j, "bulk_density_g_cm3");
  b.target_bulk_density_g_cm3 = number(j, "target_bulk_density_g_cm3");
  b.bulk_density_error_pct = number(j, "bulk_density_error_pct");
  b.container_diameter_mm = number(j, "container_diameter_mm");
  b.container_height_mm = number(j, "container_height_mm");
  b.settle_time_s = number(j, "settle_time_s");
  b.dt_s = number(j, "dt_s");
  b.wall_s = number(j, "wall_s");
  b.metadata_json = j.at("metadata_json").get<std::string>();
  return b;
}

json run_json(const sim::TwinRun& r) {
  return {{"curve", curve_json(r.curve)},
          {"peaks", peaks_json(r.peaks)},
          {"metadata_json", r.metadata_json},
          {"wall_s", r.wall_s},
          {"seed", r.seed},
          {"dt_s", r.dt_s},
          {"steps", r.steps},
          {"contact_z_mm", r.contact_z_mm},
          {"bed", bed_json(r.bed)},
          {"extraction_window_mm", r.extraction_window_mm},
          {"extraction_end_mm", r.extraction_end_mm},
          {"ended_when_free", r.ended_when_free}};
}

sim::TwinRun run_from(const json& j) {
  sim::TwinRun r;
  r.curve = curve_from(j.at("curve"));
  r.peaks = peaks_from(j.at("peaks"));
  r.metadata_json = j.at("metadata_json").get<std::string>();
  r.wall_s = number(j, "wall_s");
  r.seed = j.at("seed").get<std::uint64_t>();
  r.dt_s = number(j, "dt_s");
  r.steps = j.at("steps").get<std::uint64_t>();
  r.contact_z_mm = number(j, "contact_z_mm");
  r.bed = bed_from(j.at("bed"));
  r.extraction_window_mm = number(j, "extraction_window_mm");
  r.extraction_end_mm = number(j, "extraction_end_mm");
  r.ended_when_free = j.at("ended_when_free").get<bool>();
  return r;
}

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

}  // namespace

std::string task_json(const Task& t) {
  const json j = {{"format", "rig-task"},
                  {"version", kFormatVersion},
                  {"label", t.label},
                  {"seed", t.seed},
                  {"specimen", specimen_json(t.specimen)},
                  {"method", json::parse(common::to_json(t.method))},
                  {"bed_params", json::parse(t.bed_params.to_json())},
                  {"run_params", json::parse(t.run_params.to_json())}};
  return j.dump();
}

Task task_from_json(const std::string& text, const std::string& where) {
  try {
    const json j = json::parse(text);
    if (j.at("format").get<std::string>() != "rig-task" || j.at("version").get<int>() != kFormatVersion)
      throw std::runtime_error("not a rig task of format version " + std::to_string(kFormatVersion));
    Task t;
    t.label = j.at("label").get<std::string>();
    t.seed = j.at("seed").get<std::uint64_t>();
    t.specimen = specimen_from(j.at("specimen"));
    t.method = common::method_from_json(j.at("method").dump());
    t.bed_params = sim::TwinParams::from_json(j.at("bed_params").dump());
    t.run_params = sim::TwinParams::from_json(j.at("run_params").dump());
    return t;
  } catch (const std::exception& e) {
    throw std::runtime_error("task file '" + where + "' refused: " + e.what());
  }
}

std::string task_hash(const Task& t) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : task_json(t)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string result_json(const TaskResult& r) {
  json j = {{"format", "rig-task-result"}, {"version", kFormatVersion}, {"task", r.task_hash},
            {"ok", r.ok},                  {"error", r.error},            {"build_id", r.build_id},
            {"host", r.host},              {"started_unix_s", r.started_unix_s},
            {"finished_unix_s", r.finished_unix_s}};
  if (r.ok) j["run"] = run_json(r.run);
  return j.dump();
}

TaskResult result_from_json(const std::string& text, const std::string& where, const std::string& expected_hash) {
  try {
    const json j = json::parse(text);
    if (j.at("format").get<std::string>() != "rig-task-result" || j.at("version").get<int>() != kFormatVersion)
      throw std::runtime_error("not a rig task result of format version " + std::to_string(kFormatVersion));
    TaskResult r;
    r.task_hash = j.at("task").get<std::string>();
    if (!expected_hash.empty() && r.task_hash != expected_hash)
      throw std::runtime_error("it answers task " + r.task_hash + ", not " + expected_hash);
    r.ok = j.at("ok").get<bool>();
    r.error = j.at("error").get<std::string>();
    r.build_id = j.at("build_id").get<std::string>();
    r.host = j.at("host").get<std::string>();
    r.started_unix_s = number(j, "started_unix_s");
    r.finished_unix_s = number(j, "finished_unix_s");
    if (r.ok) r.run = run_from(j.at("run"));
    return r;
  } catch (const std::exception& e) {
    throw std::runtime_error("result file '" + where + "' refused (malformed or partial): " + e.what());
  }
}

TaskResult run_task(const Task& t) {
  TaskResult r;
  r.task_hash = task_hash(t);
  r.build_id = std::string(common::build_id());
  r.host = host_name();
  r.started_unix_s = wall_clock_s();
  // As sim::try_run_on_beds: a bed that does not settle ends the task (the executor retries
  // it, then reports it), a replay that fails is a result, a refused parameter propagates.
  const sim::Bed bed = sim::settle_bed(t.bed_params, t.specimen, t.seed);
  try {
    r.run = sim::run_on_bed(bed, t.run_params, t.method);
    r.ok = true;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.finished_unix_s = wall_clock_s();
  return r;
}

void run_task_file(const std::string& in_path, const std::string& out_path) {
  const Task t = task_from_json(read_file(in_path), in_path);
  write_file_atomic(out_path, result_json(run_task(t)));
}

}  // namespace rig::campaign
