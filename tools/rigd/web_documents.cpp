// The browser view's documents from the database (web_documents.hpp).
#include "web_documents.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "json_line.hpp"
#include "rig/common/alignment.hpp"
#include "rig/common/method.hpp"
#include "rig/control/records_json.hpp"
#include "rig/db/export.hpp"
#include "rig/report/svg_plot.hpp"

namespace rig::rigd {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Every 4th point of a long curve at most 4000 points: the browser draws it whole.
json curve_json(const common::Curve& c) {
  const std::size_t step = std::max<std::size_t>(1, c.size() / 4000);
  json t = json::array(), d = json::array(), f = json::array();
  for (std::size_t i = 0; i < c.size(); i += step) {
    t.push_back(c[i].t_s);
    d.push_back(c[i].displacement_mm);
    f.push_back(c[i].force_n);
  }
  return {{"t_s", t}, {"displacement_mm", d}, {"force_n", f}};
}

}  // namespace

std::optional<std::string> read_whole_file(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string catalogue_json(db::Store& store) {
  json specs = json::array(), methods = json::array();
  for (const auto& s : store.list_specimens())
    if (!s.superseded_by_id)
      specs.push_back(json(control::specimen_json(s)));
  for (const auto& m : common::builtin_methods()) methods.push_back(m.name);
  for (const auto& m : store.list_methods())
    if (std::find(methods.begin(), methods.end(), m.method.name) == methods.end()) methods.push_back(m.method.name);
  return json_line({{"ok", true}, {"specimens", specs}, {"methods", methods}});
}

std::string trials_json(db::Store& store, const std::map<std::string, std::string>& f) {
  auto want = [&f](const char* k, const std::string& v) {
    auto it = f.find(k);
    return it == f.end() || it->second.empty() || it->second == v;
  };
  const auto keep = [&want](const db::TrialRecord& t) {
    std::ostringstream w;
    w << t.water_content_pct;
    return want("texture", t.texture) && want("method", t.method_name) && want("water", w.str());
  };
  return json_line({{"ok", true}, {"trials", json(control::trials_json(store, keep))}});
}

std::string calibration_json(db::Store& store) {
  json list = json::array();
  json active;
  for (const auto& c : store.list_calibrations()) {
    list.push_back(json(control::calibration_json(c)));
    if (c.active) active = json(control::calibration_json(c, true));
  }
  return json_line({{"ok", true}, {"active", active}, {"calibrations", list}});
}

// A trial's page: its record, results, curve, the curves of its replicates (same
// condition, db::Store::replicate_series) and of the twin's replays of it.
std::optional<std::string> trial_document(db::Store& store, std::int64_t id) {
  const auto t = store.trial(id);
  if (!t) return std::nullopt;
  json j{{"ok", true}, {"trial", json(control::trial_json(store, *t))}};
  if (t->status != db::TrialStatus::running) {
    const auto res = store.results_or_compute(id);
    j["results"] = {{"compressive_n", res.has_penetration ? json(res.compressive_n) : json()},
                    {"adhesive_n", res.has_extraction ? json(res.adhesive_n) : json()},
                    {"n_samples", res.n_samples}};
  }
  j["curve"] = curve_json(common::align(store.load_raw(id)));
  json reps = json::array();
  for (const auto& s : store.replicate_series()) {
    if (std::find(s.trial_ids.begin(), s.trial_ids.end(), id) == s.trial_ids.end()) continue;
    for (db::Id other : s.trial_ids)
      if (other != id) reps.push_back({{"id", other}, {"curve", curve_json(common::align(store.load_raw(other)))}});
  }
  j["replicates"] = reps;
  json twins = json::array();
  for (const auto& run : store.list_simulation_runs(id)) {
    auto full = store.simulation_run(run.id, true);
    if (full) twins.push_back({{"id", run.id}, {"seed", run.seed}, {"curve", curve_json(full->curve)}});
  }
  j["twin_runs"] = twins;
  return json_line(j);
}

std::optional<std::string> trial_download(db::Store& store, std::int64_t id, const std::string& kind) {
  if (!store.trial(id)) return std::nullopt;
  if (kind == "svg") {
    report::Plot p;
    p.title = "Trial " + std::to_string(id);
    p.x = {"Displacement", "mm", {}, {}};
    p.y = {"Force", "N", {}, {}};
    p.zero_line = true;
    report::Series s;
    for (const auto& c : common::align(store.load_raw(id))) {
      s.x.push_back(c.displacement_mm);
      s.y.push_back(c.force_n);
    }
    p.series.push_back(s);
    return report::render_svg(p);
  }
  // db::export_trial_csv writes files (fsync'ed, audited): into a private temporary
  // directory, read back, removed.
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path() / ("rigd-web-" + std::to_string(getpid()) + "-" + std::to_string(id));
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const auto paths = db::export_trial_csv(store, id, (dir / "trial.csv").string());
  auto body = read_whole_file(kind == "csv" ? paths.data_csv : paths.meta_csv);
  fs::remove_all(dir, ec);
  return body;
}

}  // namespace rig::rigd
