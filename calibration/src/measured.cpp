// import-reference and the measured conditions (trials or reference series) the
// calibration and the validation compare the twin against.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"
#include "rig/calibration/workflows.hpp"

namespace rig::calibration {

std::size_t import_reference(db::Store& store, const std::vector<std::string>& extra, std::ostream& out) {
  struct Source {
    std::string name, text;
  };
  // The paper's two measured tables (common/reference/README.md): Table 10 at 500 mm/min,
  // the calibration's speed, and Table 11 at 50 mm/min, the held-out set `rig validate`
  // compares with. The calibration selects series by speed, so Table 11 never enters it.
  std::vector<Source> sources{{"paper Table 10", std::string(common::reference_csv("forces_500mm_min.csv"))},
                              {"paper Table 11", std::string(common::reference_csv("forces_50mm_min.csv"))}};
  for (const auto& path : extra) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("import-reference: cannot open '" + path + "'");
    std::stringstream ss;
    ss << f.rdbuf();
    sources.push_back({path, ss.str()});
  }
  // One transaction for every file given: a row the store refuses (a series already stored
  // with other values, twice in one file with different values) leaves nothing imported.
  std::vector<db::ReferenceSeries> batch;
  std::vector<std::pair<std::string, std::size_t>> counts;  // rows per source, reported once stored
  for (const auto& s : sources) {
    const auto rows = common::parse_force_table(s.text, s.name);
    for (const auto& r : rows) {
      db::ReferenceSeries rs;
      rs.texture = r.texture;
      rs.water_content_pct = r.water_content_pct;
      rs.penetration_speed_mm_min = r.penetration_speed_mm_min;
      rs.extraction_speed_mm_min = r.extraction_speed_mm_min;
      rs.compressive_n = r.compressive_n;
      rs.adhesive_n = r.adhesive_n;
      if (r.compressive_sd_n >= 0) rs.compressive_sd_n = r.compressive_sd_n;
      if (r.adhesive_sd_n >= 0) rs.adhesive_sd_n = r.adhesive_sd_n;
      // Tables 10 and 11 give no n; the paper ran ten replicates per condition (§2.3).
      rs.n = r.n > 0 ? r.n : 10;
      rs.source = s.name;
      rs.kind = "reference";
      batch.push_back(std::move(rs));
    }
    counts.emplace_back(s.name, rows.size());
  }
  store.add_reference_series(batch);
  for (const auto& [name, rows] : counts)
    out << "import-reference: " << rows << " series from " << name << " (peak values, no curves, kind=reference)\n";
  return batch.size();
}

namespace {

using ConditionKey = std::tuple<std::string, double, double>;  // texture, w, speed

ConditionKey key_of(const MeasuredCondition& m) {
  return {m.texture, m.water_content_pct, m.penetration_speed_mm_min};
}

// One replicate series of stored trials as a measured condition: each trial's peaks (a
// peak whose phase did not happen is no replicate), the specimen of its first trial. The
// series holds no excluded trial (db::Store::replicate_series); the source names them, so
// a calibration or validation record says what it left out.
MeasuredCondition condition_from_trials(db::Store& store, const db::ReplicateSeries& rs) {
  MeasuredCondition m;
  m.texture = common::normalize_texture(rs.key.texture);
  m.water_content_pct = rs.key.water_content_pct;
  m.penetration_speed_mm_min = rs.key.penetration_speed_mm_min;
  m.from_trials = true;
  m.trial_ids = rs.trial_ids;
  auto join = [](const std::vector<db::Id>& v) {
    std::string s;
    for (auto id : v) s += (s.empty() ? "" : ",") + std::to_string(id);
    return s;
  };
  for (auto id : rs.trial_ids) {
    const auto r = store.results_or_compute(id);
    if (r.has_penetration) m.compressive_replicates.push_back(r.compressive_n);
    if (r.has_extraction) m.adhesive_replicates.push_back(r.adhesive_n);
  }
  m.compressive_n = common::summarize(m.compressive_replicates);
  m.adhesive_n = common::summarize(m.adhesive_replicates);
  m.source = "trials " + join(rs.trial_ids) + " (" + rs.key.method_name + " v" + std::to_string(rs.key.method_version) +
             (rs.excluded_trial_ids.empty() ? "" : "; excluded " + join(rs.excluded_trial_ids)) + ")";
  const auto t = store.trial(rs.trial_ids.front());
  const auto sp = t ? store.specimen(t->specimen_id) : std::nullopt;
  if (!sp) throw std::runtime_error("trial " + std::to_string(rs.trial_ids.front()) + " has no specimen");
  m.specimen = sp->specimen;
  m.method_name = rs.key.method_name;
  m.method_version = rs.key.method_version;
  const auto method = store.method(t->method_id);
  if (!method) throw std::runtime_error("trial " + std::to_string(t->id) + " has no method record");
  m.penetration_depth_mm = method->method.penetration_depth_mm;
  m.extraction_speed_mm_min = method->method.extraction_speed_mm_min;
  return m;
}

// One imported reference series (peak means and SDs, no replicates) as a measured
// condition, with the paper's specimen for it when there is one.
MeasuredCondition condition_from_reference(const db::ReferenceSeries& r) {
  MeasuredCondition m;
  m.texture = common::normalize_texture(r.texture);
  m.water_content_pct = r.water_content_pct;
  m.penetration_speed_mm_min = r.penetration_speed_mm_min;
  const std::size_t n = r.n ? static_cast<std::size_t>(*r.n) : 1;
  m.compressive_n = {n, r.compressive_n, r.compressive_sd_n.value_or(0.0), 0, r.compressive_n, r.compressive_n};
  m.adhesive_n = {n, r.adhesive_n, r.adhesive_sd_n.value_or(0.0), 0, r.adhesive_n, r.adhesive_n};
  m.source = r.source;
  try {
    m.specimen = common::reference_specimen_at(m.texture, m.water_content_pct);
  } catch (const std::invalid_argument& e) {
    m.specimen_error = r.source + ": " + e.what();
  }
  return m;
}

}  // namespace

namespace {

bool same_speed(double a, double b) { return std::abs(a - b) < 1e-6; }

void sort_by_condition(std::vector<MeasuredCondition>& v) {
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return std::tie(a.penetration_speed_mm_min, a.texture, a.water_content_pct, a.method_name, a.method_version) <
           std::tie(b.penetration_speed_mm_min, b.texture, b.water_content_pct, b.method_name, b.method_version);
  });
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// "trials 3,4 (paper-500 v1, 30 mm deep, extraction 5 mm/min)"
std::string series_name(const MeasuredCondition& m) {
  std::string ids;
  for (auto id : m.trial_ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
  return (m.trial_ids.size() == 1 ? "trial " : "trials ") + ids + " (" + m.method_name + " v" +
         std::to_string(m.method_version) + ", " + g(m.penetration_depth_mm) + " mm deep, extraction " +
         g(m.extraction_speed_mm_min) + " mm/min)";
}

// Of several series of one condition (different methods), the one the calibration and the
// validation compare the twin with: the one that follows the paper's protocol (the twin
// replays that protocol, common::paper_method_at_speed); with none or several such, the
// largest of those (the earliest among equals). The taken series says what was left out.
MeasuredCondition choose_series(std::vector<MeasuredCondition> series) {
  if (series.size() == 1) return std::move(series.front());
  std::vector<std::size_t> paper;
  for (std::size_t i = 0; i < series.size(); ++i)
    if (follows_paper_protocol(series[i])) paper.push_back(i);
  std::vector<std::size_t> candidates = paper;
  if (candidates.empty())
    for (std::size_t i = 0; i < series.size(); ++i) candidates.push_back(i);
  std::size_t best = candidates.front();
  for (auto i : candidates)
    if (series[i].trial_ids.size() > series[best].trial_ids.size() ||
        (series[i].trial_ids.size() == series[best].trial_ids.size() && series[i].trial_ids < series[best].trial_ids))
      best = i;
  const auto& b = series[best];
  std::string note = b.texture + " " + g(b.water_content_pct) + " % at " + g(b.penetration_speed_mm_min) +
                     " mm/min has " + std::to_string(series.size()) + " series: took " + series_name(b);
  if (paper.size() == 1)
    note += ", the one that follows the paper's protocol (30 mm deep, extraction 5 mm/min, §2.3)";
  else if (paper.empty())
    note += ", the largest: none follows the paper's protocol (30 mm deep, extraction 5 mm/min, §2.3)";
  else
    note += ", the largest of the " + std::to_string(paper.size()) + " that follow the paper's protocol";
  note += "; left out ";
  bool first = true;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (i == best) continue;
    note += (first ? "" : ", ") + series_name(series[i]);
    first = false;
  }
  MeasuredCondition taken = std::move(series[best]);
  taken.selection_note = std::move(note);
  return taken;
}

}  // namespace

bool follows_paper_protocol(const MeasuredCondition& m) {
  if (!m.from_trials) return false;
  // The paper's three protocols differ in the penetration speed only, and a series' speed is
  // its condition's: what remains to match is the depth and the extraction speed.
  const auto paper = *common::find_builtin_method("paper-500");
  return std::abs(m.penetration_depth_mm - paper.penetration_depth_mm) < 1e-6 &&
         std::abs(m.extraction_speed_mm_min - paper.extraction_speed_mm_min) < 1e-6;
}

std::vector<MeasuredCondition> measured_series(db::Store& store, std::optional<double> speed) {
  std::vector<MeasuredCondition> out;
  for (const auto& rs : store.replicate_series()) {
    if ((speed && !same_speed(rs.key.penetration_speed_mm_min, *speed)) || rs.trial_ids.empty()) continue;
    out.push_back(condition_from_trials(store, rs));
  }
  sort_by_condition(out);
  return out;
}

std::vector<MeasuredCondition> measured_conditions(db::Store& store, std::optional<double> speed,
                                                   const std::string& source) {
  if (source != "auto" && source != "trials" && source != "reference")
    throw std::invalid_argument("--source must be auto, trials or reference (got '" + source + "')");
  std::map<ConditionKey, std::vector<MeasuredCondition>> series_of;
  std::map<ConditionKey, MeasuredCondition> refs;
  if (source != "reference")
    for (auto& m : measured_series(store, speed)) series_of[key_of(m)].push_back(std::move(m));
  if (source != "trials") {
    for (const auto& r : store.list_reference_series()) {
      if (speed && !same_speed(r.penetration_speed_mm_min, *speed)) continue;
      MeasuredCondition m = condition_from_reference(r);
      const ConditionKey k = key_of(m);
      if (!refs.count(k)) refs[k] = std::move(m);
    }
  }
  std::vector<MeasuredCondition> out;
  for (auto& [k, series] : series_of) out.push_back(choose_series(std::move(series)));
  for (auto& [k, m] : refs)
    if (!series_of.count(k)) out.push_back(std::move(m));
  sort_by_condition(out);
  return out;
}

Calibration load_calibration(db::Store& store, const std::string& name) {
  auto rec = name.empty() ? store.active_calibration() : store.calibration(name);
  if (!rec) {
    if (name.empty())
      throw std::runtime_error("no active calibration: run `rig calibrate` first (after `rig import-reference` on a "
                               "fresh database), or pass --calibration NAME");
    std::string known;
    for (const auto& c : store.list_calibrations()) known += (known.empty() ? "" : ", ") + c.name;
    throw std::runtime_error("no calibration named '" + name + "' (stored: " + (known.empty() ? "none" : known) + ")");
  }
  Calibration c = calibration_from_json(rec->payload_json);
  c.name = rec->name;
  c.created_at = rec->created_at;
  return c;
}

}  // namespace rig::calibration
