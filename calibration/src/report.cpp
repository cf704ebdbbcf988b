// rig report: tables shaped like the paper's Tables 10, 12, 13 (CSV) and figures like
// Figs. 7 and 10 plus force-displacement overlays of replayed trials (SVG), with an index.
// The measured part (the table of every condition, each trial's and each condition's
// figures) needs no calibration; --measured writes it alone.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <stdexcept>

#include "rig/common/alignment.hpp"
#include "rig/common/csv.hpp"
#include "rig/common/paths.hpp"
#include "rig/report/figures.hpp"
#include "rig/common/reference.hpp"
#include "rig/calibration/trial_figures.hpp"
#include "rig/calibration/workflows.hpp"

namespace rig::calibration {
namespace {

using common::csv_number;
namespace fs = std::filesystem;

std::string speed_str(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A legend entry for points that are means: "what (mean ± SD)" only where there is an SD to
// draw. At n = 1 there is none: "what (n = 1, no SD)"; some points of each: both said.
std::string spread_label(const std::string& what, const std::vector<std::size_t>& ns,
                         const std::string& mean_words = "mean ± SD") {
  const bool all_single = std::all_of(ns.begin(), ns.end(), [](std::size_t n) { return n <= 1; });
  const bool any_single = std::any_of(ns.begin(), ns.end(), [](std::size_t n) { return n <= 1; });
  if (all_single) return what + " (n = 1, no SD)";
  return what + " (" + mean_words + (any_single ? "; n = 1: no SD" : "") + ")";
}

// Measured vs simulated peaks per texture, one panel per texture (Figs. 7 and 10). The
// simulated points are seed means: sim_what is labelled with their spread (spread_label).
std::vector<report::TexturePeaks> peaks_by_texture(
    const std::vector<std::tuple<std::string, double, common::Summary, common::Summary>>& rows,
    const std::string& sim_what, const std::string& sim_mean_words, const std::string& measured_label = "measured") {
  std::map<std::string, report::TexturePeaks> m;
  std::map<std::string, std::vector<std::size_t>> seeds;
  for (const auto& [tex, w, meas, sim] : rows) {
    auto& t = m[tex];
    t.texture = tex;
    t.measured_label = measured_label;
    t.measured.push_back({w, meas.mean, meas.n > 1 ? meas.sd : 0.0});
    t.simulated.push_back({w, sim.mean, sim.n > 1 ? sim.sd : 0.0});
    seeds[tex].push_back(sim.n);
  }
  for (auto& [tex, t] : m) t.simulated_label = spread_label(sim_what, seeds[tex], sim_mean_words);
  std::vector<report::TexturePeaks> out;
  for (const char* tex : {"sandy loam", "sandy clay loam", "loam"})
    if (m.count(tex)) out.push_back(std::move(m[tex])), m.erase(tex);
  for (auto& [k, v] : m) out.push_back(std::move(v));
  return out;
}

// The files of a report, written as they are added, with their descriptions for the index.
struct ReportFiles {
  fs::path dir;
  std::vector<std::string> files;
  std::vector<std::pair<std::string, std::string>> index;  // file, description
  void add(const std::string& name, const std::string& text, const std::string& what) {
    const auto p = dir / name;
    std::ofstream f(p, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write '" + p.string() + "'");
    f << text;
    files.push_back(p.string());
    index.emplace_back(name, what);
  }
};

// Every measured series: each method's series of the lab's trials (two methods at one
// condition are two rows) and the imported reference series (the paper's Table 10 and any
// file imported next to it), both listed where both exist, each row saying which it is.
std::vector<MeasuredCondition> measured_rows(db::Store& store) {
  auto rows = measured_series(store, std::nullopt);
  for (auto& r : measured_conditions(store, std::nullopt, "reference")) rows.push_back(std::move(r));
  return rows;
}

std::string source_label(const MeasuredCondition& m) {
  return m.from_trials ? "lab trials (n=" + std::to_string(m.trial_ids.size()) + ")" : m.source;
}

// A calibrated condition's source as the tables show it: "trials 3,4,5 (paper-500 v1)"
// becomes "lab trials (n=3)"; a reference source ("paper Table 10") stays as it is.
std::string source_label(const std::string& source) {
  if (source.rfind("trials ", 0) != 0) return source;
  const auto ids = source.substr(7, source.find(' ', 7) - 7);
  return "lab trials (n=" + std::to_string(std::count(ids.begin(), ids.end(), ',') + 1) + ")";
}

// "paper-500 v1" for a series of trials, "" for a reference series.
std::string method_label(const MeasuredCondition& m) {
  return m.from_trials ? m.method_name + " v" + std::to_string(m.method_version) : "";
}

std::string trial_list(const MeasuredCondition& m) {
  std::string ids;
  for (auto id : m.trial_ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
  return ids;
}

// SD and CV mean something from two replicates on; a reference series without an SD
// (stored as 0) has none either.
bool has_spread(const MeasuredCondition& m, const common::Summary& s) { return s.n > 1 && (m.from_trials || s.sd > 0); }
double cv_pct(const common::Summary& s) { return s.mean != 0 ? 100 * s.sd / std::abs(s.mean) : 0.0; }

// Table 10 (and 11, ...): measured forces per condition and speed; SD and CV empty where
// there is no spread (n = 1).
void add_measured_table(ReportFiles& written, const std::vector<MeasuredCondition>& measured) {
  std::ostringstream s;
  common::CsvWriter w(s);
  w.row({"texture", "water_content_pct", "penetration_speed_mm_min", "method", "penetration_depth_mm", "n",
         "compressive_mean_n", "compressive_sd_n", "compressive_cv_pct", "adhesive_mean_n", "adhesive_sd_n",
         "adhesive_cv_pct", "source", "trials"});
  auto spread = [](const MeasuredCondition& m, const common::Summary& x) -> std::pair<std::string, std::string> {
    if (!has_spread(m, x)) return {"", ""};
    return {csv_number(x.sd), csv_number(cv_pct(x))};
  };
  for (const auto& m : measured) {
    const auto [csd, ccv] = spread(m, m.compressive_n);
    const auto [asd, acv] = spread(m, m.adhesive_n);
    w.row({m.texture, csv_number(m.water_content_pct), csv_number(m.penetration_speed_mm_min), method_label(m),
           m.from_trials ? csv_number(m.penetration_depth_mm) : "", std::to_string(m.compressive_n.n),
           csv_number(m.compressive_n.mean), csd, ccv, csv_number(m.adhesive_n.mean), asd, acv, source_label(m),
           trial_list(m)});
  }
  written.add("table10_measured_forces.csv", s.str(),
      "Measured compressive and adhesive forces per texture, water content, speed and method (n, mean, SD, CV; "
      "source: the lab's trials or the paper's Table 10)");
}

// The measured table as text cells: SD and CV "–" where there is no spread.
std::vector<std::vector<std::string>> measured_cells(const std::vector<MeasuredCondition>& measured) {
  auto f = [](double v, int decimals) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return std::string(b);
  };
  std::vector<std::vector<std::string>> rows{{"texture", "water %", "speed mm/min", "method", "depth mm", "n",
                                              "compressive N", "SD", "CV %", "adhesive N", "SD", "CV %", "source"}};
  for (const auto& m : measured) {
    std::vector<std::string> r{m.texture,
                               f(m.water_content_pct, 1),
                               f(m.penetration_speed_mm_min, 0),
                               m.from_trials ? method_label(m) : "–",
                               m.from_trials ? f(m.penetration_depth_mm, 0) : "–",
                               std::to_string(m.compressive_n.n)};
    for (const auto* x : {&m.compressive_n, &m.adhesive_n}) {
      const int d = x == &m.compressive_n ? 2 : 3;
      r.push_back(f(x->mean, d));
      r.push_back(has_spread(m, *x) ? f(x->sd, d) : "–");
      r.push_back(has_spread(m, *x) ? f(cv_pct(*x), 1) : "–");
    }
    r.push_back(source_label(m));
    rows.push_back(std::move(r));
  }
  return rows;
}

// Columns padded by code points (the "–" is one character in three bytes).
void print_cells(std::ostream& out, const std::vector<std::vector<std::string>>& rows) {
  auto width = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  std::vector<std::size_t> w;
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (w.size() <= i) w.push_back(0);
      w[i] = std::max(w[i], width(r[i]));
    }
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i)
      line += r[i] + (i + 1 < r.size() ? std::string(w[i] - width(r[i]) + 2, ' ') : "");
    out << line << "\n";
  }
}

// The lab's trials against the reference series (the paper's Table 10) per texture, peak
// force against water content, for each speed the trials were run at.
void add_measured_peak_figures(ReportFiles& written, const std::vector<MeasuredCondition>& measured) {
  std::set<double> speeds;
  for (const auto& m : measured)
    if (m.from_trials) speeds.insert(m.penetration_speed_mm_min);
  for (double speed : speeds) {
    for (const bool adhesive : {true, false}) {
      // Per texture: the reference points, and each method's lab series as its own line.
      std::map<std::string, report::TexturePeaks> by_texture;
      std::map<std::string, std::map<std::string, std::pair<std::vector<report::PeakPoint>, std::vector<std::size_t>>>>
          lab;  // texture -> method -> points, n per point
      for (const auto& m : measured) {
        if (std::abs(m.penetration_speed_mm_min - speed) > 1e-6) continue;
        const auto& x = adhesive ? m.adhesive_n : m.compressive_n;
        auto& t = by_texture[m.texture];
        t.texture = m.texture;
        t.simulated_label = "reference (paper Table 10)";
        const report::PeakPoint p{m.water_content_pct, x.mean, has_spread(m, x) ? x.sd : 0.0};
        if (!m.from_trials) {
          t.simulated.push_back(p);
          continue;
        }
        auto& [points, ns] = lab[m.texture][method_label(m) + ", " + speed_str(m.penetration_depth_mm) + " mm"];
        points.push_back(p);
        ns.push_back(x.n);
      }
      std::vector<report::TexturePeaks> panels;
      for (auto& [tex, t] : by_texture) {
        if (!lab.count(tex)) continue;
        for (auto& [method, pn] : lab[tex]) {
          const std::string label = spread_label(method, pn.second);
          if (t.measured.empty()) t.measured = std::move(pn.first), t.measured_label = label;
          else t.more_measured.push_back({label, std::move(pn.first)});
        }
        panels.push_back(std::move(t));
      }
      const std::string q = adhesive ? "Adhesive force" : "Compressive force", sp = speed_str(speed);
      written.add(std::string("fig_measured_") + (adhesive ? "adhesive_" : "compressive_") + sp + "mm_min.svg",
                  report::render_svg(report::peak_vs_water_figure(q + " at " + sp + " mm/min: the lab's trials and the reference", q, panels)),
                  q + " against water content per texture at " + sp + " mm/min, the lab's trials next to the reference series");
    }
  }
}

// Per trial and per condition figures of the lab's trials.
void add_trial_figures(ReportFiles& written, db::Store& store, const std::vector<MeasuredCondition>& measured) {
  for (const auto& m : measured) {
    if (!m.from_trials) continue;
    written.add("series_" + condition_stem(m) + ".svg", report::render_svg(stored_series_figure(store, m)),
                "Replicates of " + condition_title(m) + " overlaid" +
                    (m.trial_ids.size() > 1 ? ", mean ± SD" : " (n = 1, no SD)") + " (trials " + trial_list(m) + ")");
    for (auto id : m.trial_ids)
      written.add("trial_" + std::to_string(id) + ".svg", report::render_svg(stored_trial_figure(store, id)),
                  "Trial " + std::to_string(id) + " (" + condition_title(m) + "): force against depth, peaks marked");
  }
}

// Tables 12 and 13 (calibrated values, measured vs DEM) and ours next to the paper's.
void add_rate_table(ReportFiles& written, const Calibration& c);

void add_calibration_tables(ReportFiles& written, const Calibration& c) {
  std::ostringstream t12, t13, map;
  common::CsvWriter w12(t12), w13(t13), wm(map);
  w12.row({"texture", "water_content_pct", "surface_energy_j_m2", "compressive_exp_n", "compressive_dem_mean_n",
           "compressive_dem_sd_n", "abs_error_n", "rel_error_pct", "seeds", "exp_source"});
  w13.row({"texture", "water_content_pct", "pull_off_force_n", "adhesive_exp_n", "adhesive_dem_mean_n",
           "adhesive_dem_sd_n", "abs_error_n", "rel_error_pct", "seeds", "converged", "evaluations", "exp_source"});
  for (const auto& k : c.conditions) {
    w12.row({k.texture, csv_number(k.water_content_pct), csv_number(k.surface_energy_j_m2),
             csv_number(k.compressive_exp_n), csv_number(k.compressive_sim_mean_n), csv_number(k.compressive_sim_sd_n),
             csv_number(std::abs(k.compressive_sim_mean_n - k.compressive_exp_n)),
             csv_number(k.compressive_exp_n ? 100 * (k.compressive_sim_mean_n - k.compressive_exp_n) / k.compressive_exp_n : 0),
             std::to_string(k.seeds), source_label(k.source)});
    w13.row({k.texture, csv_number(k.water_content_pct), csv_number(k.pull_off_force_n), csv_number(k.adhesive_exp_n),
             csv_number(k.adhesive_sim_mean_n), csv_number(k.adhesive_sim_sd_n),
             csv_number(std::abs(k.adhesive_sim_mean_n - k.adhesive_exp_n)), csv_number(100 * k.rel_error),
             std::to_string(k.seeds), k.converged ? "yes" : "no", std::to_string(k.evaluations),
             source_label(k.source)});
  }
  wm.row({"texture", "water_content_pct", "surface_energy_j_m2", "pull_off_force_n", "paper_surface_energy_as_printed",
          "paper_pull_off_force_n"});
  const auto paper = common::paper_calibration();
  for (const auto& k : c.conditions) {
    std::string pdg, pf0;
    for (const auto& p : paper)
      if (p.texture == k.texture && std::abs(p.water_content_pct - k.water_content_pct) < 1e-6)
        pdg = csv_number(p.surface_energy_as_printed), pf0 = csv_number(p.pull_off_force_n);
    wm.row({k.texture, csv_number(k.water_content_pct), csv_number(k.surface_energy_j_m2),
            csv_number(k.pull_off_force_n), pdg, pf0});
  }
  written.add("table12_surface_energy.csv", t12.str(),
      "Calibrated surface energy (J/m^2) and compressive force, measured vs DEM (Table 12 shape; compression not fitted)");
  written.add("table13_pull_off_force.csv", t13.str(),
      "Calibrated pull-off force f0 (N) and adhesive force, measured vs DEM (Table 13 shape; fitted, eq. 6)");
  written.add("calibration_vs_paper.csv", map.str(),
      "Our calibrated values next to the paper's (Table 12's surface energy as printed, see reference README)");
  add_rate_table(written, c);
}

// Calibrations at two or more speeds: per condition and speed the measured and the twin's
// compression at that speed's fitted G, and β with its interval; then the pooled β per texture.
void add_rate_table(ReportFiles& written, const Calibration& c) {
  if (c.speeds_mm_min.size() < 2) return;
  std::ostringstream t;
  common::CsvWriter w(t);
  w.row({"texture", "water_content_pct", "speed_mm_min", "compressive_exp_n", "compressive_dem_mean_n",
         "compressive_dem_se_n", "shear_modulus_pa", "adhesive_exp_n", "beta", "beta_se", "beta_ci95_low",
         "beta_ci95_high", "exp_source", "note"});
  for (const auto& k : c.conditions) {
    if (!k.rate) continue;
    const auto& r = *k.rate;
    for (std::size_t i = 0; i < r.speeds_mm_min.size(); ++i) {
      auto at = [&](const std::vector<double>& v) { return i < v.size() ? csv_number(v[i]) : std::string(); };
      w.row({k.texture, csv_number(k.water_content_pct), csv_number(r.speeds_mm_min[i]), at(r.compressive_exp_n),
             at(r.compressive_sim_mean_n), at(r.compressive_sim_se_n), at(r.shear_modulus_pa), at(r.adhesive_exp_n),
             csv_number(r.exponent), csv_number(r.se), csv_number(r.ci_low), csv_number(r.ci_high),
             i < r.sources.size() ? source_label(r.sources[i]) : std::string(), r.note});
    }
  }
  for (const auto& m : c.mapping)
    if (m.pooled_rate_conditions > 0)
      w.row({m.texture, "pooled", "", "", "", "", "", "", csv_number(m.pooled_rate_exponent),
             csv_number(m.pooled_rate_se), csv_number(m.pooled_rate_ci_low), csv_number(m.pooled_rate_ci_high), "",
             "random-effects mean of " + std::to_string(m.pooled_rate_conditions) +
                 " conditions; between-condition SD " + csv_number(m.pooled_rate_between_sd)});
  written.add("rate_law.csv", t.str(),
              c.rate_acts_on == sim::RateLaw::soil_stiffness
                  ? "The rate law G_pen = G (v/v_ref)^beta per condition: compression measured and simulated at each "
                    "calibrated speed, beta with its bootstrap interval over the seeds, and pooled per texture"
                  : "The rate law F = F_twin (v/v_ref)^beta on the compressive force per condition: compression "
                    "measured and predicted at each calibrated speed, beta with its bootstrap interval over the seeds, "
                    "and pooled per texture");
}

// Figs. 7 and the compressive counterpart: measured vs calibrated DEM per texture.
void add_calibration_figures(ReportFiles& written, const Calibration& c) {
  std::vector<std::tuple<std::string, double, common::Summary, common::Summary>> adh, comp;
  // Whose measurements the twin was fitted to: one source, or several.
  std::set<std::string> sources;
  for (const auto& k : c.conditions) sources.insert(k.source.rfind("trials ", 0) == 0 ? "lab trials" : k.source);
  const std::string measured = sources.size() == 1 ? "measured (" + *sources.begin() + ")" : "measured";
  for (const auto& k : c.conditions) {
    adh.emplace_back(k.texture, k.water_content_pct, common::Summary{1, k.adhesive_exp_n},
                     common::Summary{k.seeds, k.adhesive_sim_mean_n, k.adhesive_sim_sd_n});
    comp.emplace_back(k.texture, k.water_content_pct, common::Summary{1, k.compressive_exp_n},
                      common::Summary{k.seeds, k.compressive_sim_mean_n, k.compressive_sim_sd_n});
  }
  char sub[200];
  std::snprintf(sub, sizeof sub, " (calibration '%s', %g mm/min: R² = %.3f, RMSE = %.3f N)", c.name.c_str(),
                c.penetration_speed_mm_min, c.adhesion_fit.r2, c.adhesion_fit.rmse);
  written.add("fig7_adhesion_calibration.svg",
      report::render_svg(report::peak_vs_water_figure("Adhesive force: measured vs DEM" + std::string(sub), "Adhesive force",
                                      peaks_by_texture(adh, "DEM", "seed mean ± SD", measured))),
      "Adhesive force against water content per texture, measured vs calibrated DEM (Fig. 7)");
  written.add("fig_compressive_calibration.svg",
      report::render_svg(report::peak_vs_water_figure("Compressive force: measured vs DEM at the calibration speed",
                                      "Compressive force", peaks_by_texture(comp, "DEM", "seed mean ± SD", measured))),
      "Compressive force against water content per texture, measured vs DEM (not fitted)");
}

// Validation runs of this calibration, grouped by speed (Fig. 10).
void add_validation_figures(ReportFiles& written, db::Store& store, const Calibration& c,
                            const std::vector<MeasuredCondition>& measured) {
  const auto rec = store.calibration(c.name);
  std::map<double, std::map<std::pair<std::string, double>, std::pair<std::vector<double>, std::vector<double>>>> val;
  std::map<db::Id, double> speed_of_method;
  for (const auto& r : store.list_simulation_runs()) {
    if (r.purpose != "validate" || !rec || r.calibration_id != rec->id) continue;
    if (!speed_of_method.count(r.method_id)) {
      const auto m = store.method(r.method_id);
      speed_of_method[r.method_id] = m ? m->method.penetration_speed_mm_min : 0.0;
    }
    auto& cell = val[speed_of_method[r.method_id]][{common::normalize_texture(r.texture), r.water_content_pct}];
    cell.first.push_back(r.adhesive_n);
    cell.second.push_back(r.compressive_n);
  }
  for (const auto& [speed, cells] : val) {
    std::vector<std::tuple<std::string, double, common::Summary, common::Summary>> va, vc;
    for (const auto& m : measured) {
      if (std::abs(m.penetration_speed_mm_min - speed) > 1e-6) continue;
      auto it = cells.find({m.texture, m.water_content_pct});
      if (it == cells.end()) continue;
      va.emplace_back(m.texture, m.water_content_pct, m.adhesive_n, common::summarize(it->second.first));
      vc.emplace_back(m.texture, m.water_content_pct, m.compressive_n, common::summarize(it->second.second));
    }
    if (va.empty()) continue;
    const std::string sp = speed_str(speed);
    written.add("fig10_validation_" + sp + "mm_min_adhesive.svg",
        report::render_svg(report::peak_vs_water_figure("Validation at " + sp + " mm/min: adhesive force", "Adhesive force",
                                        peaks_by_texture(va, "DEM prediction", "mean ± SD"))),
        "Validation at " + sp + " mm/min, adhesive force, measured vs predicted (Fig. 10B)");
    written.add("fig10_validation_" + sp + "mm_min_compressive.svg",
        report::render_svg(report::peak_vs_water_figure("Validation at " + sp + " mm/min: compressive force", "Compressive force",
                                        peaks_by_texture(vc, "DEM prediction", "mean ± SD"))),
        "Validation at " + sp + " mm/min, compressive force, measured vs predicted (Fig. 10A)");
  }
}

// Overlays of every replayed trial (the latest replay's seeds).
void add_replay_overlays(ReportFiles& written, db::Store& store) {
  std::map<db::Id, std::vector<db::SimulationRun>> replays;
  for (auto& r : store.list_simulation_runs())
    if (r.trial_id && r.purpose == "replay") replays[*r.trial_id].push_back(r);
  for (auto& [trial_id, runs] : replays) {
    std::vector<common::Curve> curves;
    std::vector<std::string> labels;
    // The last replay: runs are listed in id order; keep the last block of distinct seeds.
    std::set<std::uint64_t> seen;
    std::vector<db::SimulationRun> last;
    for (auto it = runs.rbegin(); it != runs.rend() && seen.insert(it->seed).second; ++it) last.insert(last.begin(), *it);
    for (const auto& r : last) {
      auto full = store.simulation_run(r.id, true);
      if (!full) continue;
      curves.push_back(full->curve);
      labels.push_back("DEM seed " + std::to_string(r.seed));
    }
    const common::Curve measured_curve = common::align(store.load_raw(trial_id));
    const auto t = store.trial(trial_id);
    const std::string title = "Trial " + std::to_string(trial_id) + (t ? ": " + t->texture + ", " +
                              speed_str(t->water_content_pct) + " % water, " + t->method_name : "");
    written.add("overlay_trial_" + std::to_string(trial_id) + ".svg",
        report::render_svg(report::force_displacement_overlay(title, &measured_curve, curves, labels), 960, 600),
        "Force-displacement: trial " + std::to_string(trial_id) + " and its twin's seeds");
  }
}

// index.html: everything on one page (SVGs inline-referenced).
std::string index_html(const std::optional<Calibration>& cal, bool measured_only,
                       const std::vector<std::vector<std::string>>& measured,
                       const std::vector<std::pair<std::string, std::string>>& index) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>SoilRig report</title>\n"
    << "<style>body{font-family:Helvetica,Arial,sans-serif;margin:2em;} img{max-width:100%;border:1px solid #ccc;"
    << "margin:1em 0;} li{margin:.3em 0;}</style></head><body>\n<h1>SoilRig report</h1>\n";
  if (measured_only) h << "<p>The lab's measurements only (<code>rig report --measured</code>): no twin, no calibration.</p>\n";
  if (cal)
    h << "<p>Calibration <b>" << report::xml_escape(cal->name) << "</b> (" << cal->created_at << "): adhesion R² = "
      << cal->adhesion_fit.r2 << ", RMSE = " << cal->adhesion_fit.rmse << " N over " << cal->conditions.size()
      << " conditions; " << cal->simulations << " simulations, " << cal->wall_s << " s.</p>\n";
  if (cal)
    for (const auto& n : cal->notes) h << "<p>Calibration note: " << report::xml_escape(n) << "</p>\n";
  if (measured.size() > 1) {
    h << "<h2>Measured forces per condition</h2>\n<table border=\"1\" cellpadding=\"4\" "
      << "style=\"border-collapse:collapse\">\n";
    for (std::size_t i = 0; i < measured.size(); ++i) {
      h << "<tr>";
      for (const auto& c : measured[i]) h << (i ? "<td>" : "<th>") << report::xml_escape(c) << (i ? "</td>" : "</th>");
      h << "</tr>\n";
    }
    h << "</table>\n<p>SD and CV need two replicates or more: “–” at n = 1.</p>\n";
  }
  h << "<ul>\n";
  for (const auto& [name, what] : index)
    h << "<li><a href=\"" << report::xml_escape(name) << "\">" << report::xml_escape(name) << "</a> — " << report::xml_escape(what) << "</li>\n";
  h << "</ul>\n";
  for (const auto& [name, what] : index)
    if (name.size() > 4 && name.substr(name.size() - 4) == ".svg")
      h << "<h3>" << report::xml_escape(what) << "</h3>\n<img src=\"" << report::xml_escape(name) << "\" alt=\"" << report::xml_escape(what)
        << "\">\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

std::vector<std::string> write_report(db::Store& store, const ReportOptions& o, std::ostream& out) {
  const fs::path dir = o.out_dir.empty() ? fs::path(common::default_home()) / "exports" / "report" : fs::path(o.out_dir);
  fs::create_directories(dir);
  ReportFiles written{dir, {}, {}};
  const auto measured = measured_rows(store);
  add_measured_table(written, measured);
  const auto cells = measured_cells(measured);
  print_cells(out, cells);
  add_measured_peak_figures(written, measured);
  add_trial_figures(written, store, measured);
  std::optional<Calibration> cal;
  if (!o.measured_only) {
    try {
      cal = load_calibration(store, o.calibration);
    } catch (const std::runtime_error& e) {
      if (!o.calibration.empty()) throw;
      out << "report: " << e.what() << " -- writing the measured part only\n";
    }
  }
  if (cal) {
    // The twin is compared with what it was calibrated against: trials where a condition
    // has them, else the reference series.
    const auto compared = measured_conditions(store, std::nullopt, "auto");
    add_calibration_tables(written, *cal);
    add_calibration_figures(written, *cal);
    add_validation_figures(written, store, *cal, compared);
  }
  if (!o.measured_only) add_replay_overlays(written, store);
  written.add("index.html", index_html(cal, o.measured_only, cells, written.index), "this page");
  out << "report: " << written.files.size() << " files in " << dir.string() << " (open " << (dir / "index.html").string()
      << " in a browser)\n";
  return written.files;
}

}  // namespace rig::calibration
