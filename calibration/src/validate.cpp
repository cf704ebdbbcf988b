// rig validate: the calibrated twin against series not used to fit it (paper §3.3):
// R², RMSE, MAE, MAPE per texture and overall, paired t-test, quadratic regression of
// force on water content per texture, two-way ANOVA texture x water content.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "rig/common/csv.hpp"
#include "rig/common/reference.hpp"
#include "rig/calibration/stored_run.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/sim/twin.hpp"

namespace rig::calibration {
namespace {

std::string wstr(double w) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", w);
  return b;
}

void print_fit(std::ostream& out, const std::string& what, const std::vector<std::pair<std::string, common::FitMetrics>>& v) {
  char buf[256];
  for (const auto& [tex, m] : v) {
    std::snprintf(buf, sizeof buf, "  %-11s %-16s n=%2zu  R^2 = %7.4f  RMSE = %8.4f N  MAE = %8.4f N  MAPE = %6.2f %%\n",
                  what.c_str(), tex.empty() ? "overall" : tex.c_str(), m.n, m.r2, m.rmse, m.mae, m.mape_pct);
    out << buf;
  }
}

}  // namespace

ValidationReport validate_calibration(db::Store& store, const ValidateOptions& o, std::ostream& out) {
  const Calibration cal = load_calibration(store, o.calibration);
  const auto cal_rec = store.calibration(cal.name);
  ValidationReport rep;
  rep.calibration = cal.name;
  const TwinOptions twin = twin_options_with_calibration(cal, o.twin, o.speedup_from_calibration);

  // Held-out series: other speeds (or the ones asked for), and at the calibration speed the
  // series of a condition that the calibration did not use (other replicates).
  std::vector<MeasuredCondition> held;
  for (auto& m : measured_conditions(store, std::nullopt, o.source)) {
    const bool cal_speed = std::abs(m.penetration_speed_mm_min - cal.penetration_speed_mm_min) < 1e-6;
    bool take;
    if (!o.speeds.empty()) {
      take = false;
      for (double s : o.speeds) take = take || std::abs(s - m.penetration_speed_mm_min) < 1e-6;
      if (take && cal_speed) {
        const auto* used = cal.condition(m.texture, m.water_content_pct);
        take = !used || used->source != m.source;
      }
    } else if (!cal_speed) {
      take = true;
    } else {
      const auto* used = cal.condition(m.texture, m.water_content_pct);
      take = used && used->source != m.source;
    }
    if (take) held.push_back(std::move(m));
  }
  // Series the calibrated twin cannot predict are named and left out before any simulation
  // runs: no Table 8 specimen for the water content, or a texture the calibration lacks.
  // A water content outside the calibrated range takes the nearest end's values (noted).
  std::erase_if(held, [&](const MeasuredCondition& m) {
    std::string why = m.specimen_error;
    if (why.empty() && !cal.mapping_for(m.texture))
      why = m.source + ": calibration '" + cal.name + "' has no parameters for " + m.texture;
    if (why.empty()) return false;
    rep.notes.push_back("left out: " + why);
    out << "validate: left out: " << why << "\n";
    return true;
  });

  std::map<std::pair<std::string, double>, std::vector<double>> sim_adh_rep, sim_comp_rep;
  if (held.empty()) {
    if (!o.in_sample_if_none)
      throw std::runtime_error("no series held out from calibration '" + cal.name +
                               "': import or record series at another speed (e.g. `rig import-reference --forces "
                               "FILE.csv`) or pass --in-sample");
    rep.in_sample = true;
    rep.notes.push_back("no held-out series in the database: these are the calibration's own (in-sample) fit "
                        "figures; validation proper needs series at another speed or other replicates");
    for (const auto& k : cal.conditions) {
      ValidationRow r;
      r.measured.texture = k.texture;
      r.measured.water_content_pct = k.water_content_pct;
      r.measured.penetration_speed_mm_min = cal.penetration_speed_mm_min;
      r.measured.source = k.source;
      r.measured.adhesive_n = {1, k.adhesive_exp_n, 0, 0, k.adhesive_exp_n, k.adhesive_exp_n};
      r.measured.compressive_n = {1, k.compressive_exp_n, 0, 0, k.compressive_exp_n, k.compressive_exp_n};
      r.adhesive_sim = {k.seeds, k.adhesive_sim_mean_n, k.adhesive_sim_sd_n, 0, 0, 0};
      r.compressive_sim = {k.seeds, k.compressive_sim_mean_n, k.compressive_sim_sd_n, 0, 0, 0};
      r.tool = {k.surface_energy_j_m2, k.pull_off_force_n, false};
      rep.rows.push_back(std::move(r));
      // The per-seed values of the chosen point, for the ANOVA of the twin's replicates.
      for (auto id : k.run_ids)
        if (auto run = store.simulation_run(id, false)) {
          sim_adh_rep[{k.texture, k.water_content_pct}].push_back(run->adhesive_n);
          sim_comp_rep[{k.texture, k.water_content_pct}].push_back(run->compressive_n);
        }
    }
    out << "validate '" << cal.name << "': " << rep.notes.back() << "\n";
  } else {
    out << "validate '" << cal.name << "' on " << held.size() << " held-out series, " << o.seeds
        << " new seeds each (from " << o.first_seed << "), " << describe_extraction(twin) << "\n";
    const auto seeds = seed_list(o.seeds, o.first_seed);
    for (auto& m : held) {
      const auto t0 = std::chrono::steady_clock::now();
      ValidationRow r;
      r.tool = cal.at(m.texture, m.water_content_pct);
      if (r.tool.clamped)
        rep.notes.push_back(m.texture + " at " + wstr(m.water_content_pct) +
                            " % is outside the calibrated water contents: the nearest calibrated values were used");
      const auto params = twin_params_for(m.texture, twin, r.tool);
      const auto method = method_for_speed(m.penetration_speed_mm_min);
      const db::Id method_id = store.ensure_method(method);
      const auto batch = run_condition(m.texture, m.specimen, method, twin, r.tool, seeds);
      print_failures(batch.failed, out, "    ");
      const auto& runs = batch.runs;
      std::vector<double> adh, comp;
      const std::string pj = params.to_json();
      for (const auto& run : runs) {
        adh.push_back(run.peaks.adhesive_n);
        comp.push_back(run.peaks.compressive_n);
        store.add_simulation_run(simulation_run_record(
            {"validate", m.texture, m.water_content_pct, method_id, pj,
             cal_rec ? std::optional<db::Id>(cal_rec->id) : std::nullopt, std::nullopt, twin.stored_curve_points},
            run));
      }
      sim_adh_rep[{m.texture, m.water_content_pct}] = adh;
      sim_comp_rep[{m.texture, m.water_content_pct}] = comp;
      r.adhesive_sim = common::summarize(adh);
      r.compressive_sim = common::summarize(comp);
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "  %-16s %4g %% @ %g mm/min: adhesion %.3f vs %.3f +- %.3f N, compression %.2f vs %.2f +- %.2f N "
                    "(%.0f s)\n",
                    m.texture.c_str(), m.water_content_pct, m.penetration_speed_mm_min, m.adhesive_n.mean,
                    r.adhesive_sim.mean, r.adhesive_sim.sd, m.compressive_n.mean, r.compressive_sim.mean,
                    r.compressive_sim.sd,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      out << buf << std::flush;
      r.measured = std::move(m);
      rep.rows.push_back(std::move(r));
    }
  }

  // Agreement per texture and overall.
  std::set<std::string> textures;
  for (const auto& r : rep.rows) textures.insert(r.measured.texture);
  auto metrics = [&](const std::string& tex, bool adhesion) {
    std::vector<double> y, p;
    for (const auto& r : rep.rows)
      if (tex.empty() || r.measured.texture == tex) {
        y.push_back(adhesion ? r.measured.adhesive_n.mean : r.measured.compressive_n.mean);
        p.push_back(adhesion ? r.adhesive_sim.mean : r.compressive_sim.mean);
      }
    return common::fit_metrics(y, p);
  };
  for (const auto& t : textures) {
    rep.adhesion_fit.emplace_back(t, metrics(t, true));
    rep.compression_fit.emplace_back(t, metrics(t, false));
  }
  if (!rep.rows.empty()) {
    rep.adhesion_fit.emplace_back("", metrics("", true));
    rep.compression_fit.emplace_back("", metrics("", false));
  }
  if (rep.rows.size() >= 2) {
    std::vector<double> ma, sa, mc, sc;
    for (const auto& r : rep.rows) {
      ma.push_back(r.measured.adhesive_n.mean);
      sa.push_back(r.adhesive_sim.mean);
      mc.push_back(r.measured.compressive_n.mean);
      sc.push_back(r.compressive_sim.mean);
    }
    rep.adhesion_t = common::paired_t_test(ma, sa);
    rep.compression_t = common::paired_t_test(mc, sc);
  }
  // Quadratic regression of force on water content, per texture, for measured and simulated.
  for (const auto& t : textures) {
    std::vector<double> w, am, as, cm, cs;
    for (const auto& r : rep.rows)
      if (r.measured.texture == t) {
        w.push_back(r.measured.water_content_pct);
        am.push_back(r.measured.adhesive_n.mean);
        as.push_back(r.adhesive_sim.mean);
        cm.push_back(r.measured.compressive_n.mean);
        cs.push_back(r.compressive_sim.mean);
      }
    if (std::set<double>(w.begin(), w.end()).size() < 3) {
      rep.notes.push_back("quadratic regression for " + t + ": fewer than 3 water contents");
      continue;
    }
    rep.quadratics.push_back({t, "adhesive", "measured", common::fit_quadratic(w, am)});
    rep.quadratics.push_back({t, "adhesive", "simulated", common::fit_quadratic(w, as)});
    rep.quadratics.push_back({t, "compressive", "measured", common::fit_quadratic(w, cm)});
    rep.quadratics.push_back({t, "compressive", "simulated", common::fit_quadratic(w, cs)});
  }
  // Two-way ANOVA on replicates: the trials where there are any (all cells needed), and
  // the twin's seeds (its own replicate scatter).
  auto anova = [&](const std::string& quantity, const std::string& data,
                   const std::map<std::pair<std::string, double>, std::vector<double>>& cells) {
    std::vector<common::AnovaObservation> obs;
    for (const auto& [k, ys] : cells)
      for (double y : ys) obs.push_back({k.first, wstr(k.second), y});
    try {
      rep.anovas.push_back({quantity, data, common::two_way_anova(obs, "texture", "water_content")});
    } catch (const std::invalid_argument& e) {
      rep.notes.push_back("ANOVA of " + quantity + " (" + data + ") not possible: " + e.what());
    }
  };
  std::map<std::pair<std::string, double>, std::vector<double>> trial_adh, trial_comp;
  for (const auto& r : rep.rows)
    if (r.measured.from_trials) {
      trial_adh[{r.measured.texture, r.measured.water_content_pct}] = r.measured.adhesive_replicates;
      trial_comp[{r.measured.texture, r.measured.water_content_pct}] = r.measured.compressive_replicates;
    }
  if (!trial_adh.empty()) {
    anova("adhesive", "replicate trials", trial_adh);
    anova("compressive", "replicate trials", trial_comp);
  } else {
    rep.notes.push_back("ANOVA on measured replicates: no replicate trials among these series (reference series "
                        "carry means only)");
  }
  if (!sim_adh_rep.empty()) {
    anova("adhesive", "twin seeds", sim_adh_rep);
    anova("compressive", "twin seeds", sim_comp_rep);
  }

  // Print.
  char buf[320];
  out << "\n";
  print_fit(out, "adhesion", rep.adhesion_fit);
  print_fit(out, "compression", rep.compression_fit);
  for (const auto& [name, t] : {std::pair{"adhesion", rep.adhesion_t}, std::pair{"compression", rep.compression_t}})
    if (t) {
      std::snprintf(buf, sizeof buf,
                    "  paired t-test %-11s measured - simulated: mean %+.4f N, t = %.3f, df = %.0f, p = %.4g (%s at 5 %%)\n",
                    name, t->mean_diff, t->t, t->df, t->p_two_sided, t->p_two_sided < 0.05 ? "different" : "no difference");
      out << buf;
    }
  for (const auto& q : rep.quadratics) {
    std::snprintf(buf, sizeof buf, "  quadratic %-11s %-9s %-16s F = %.4g %+.4g w %+.4g w^2   R^2 = %.4f\n",
                  q.quantity.c_str(), q.which.c_str(), q.texture.c_str(), q.fit.a, q.fit.b, q.fit.c, q.fit.r2);
    out << buf;
  }
  for (const auto& a : rep.anovas) {
    out << "  two-way ANOVA of " << a.quantity << " force (" << a.data << "), Type III:\n";
    for (const auto* t : {&a.table.a, &a.table.b, &a.table.interaction, &a.table.residual}) {
      if (t == &a.table.residual)
        std::snprintf(buf, sizeof buf, "    %-26s df %3.0f  SS %12.5g  MS %12.5g\n", t->name.c_str(), t->df, t->ss, t->ms);
      else
        std::snprintf(buf, sizeof buf, "    %-26s df %3.0f  SS %12.5g  MS %12.5g  F %10.4g  p %.4g\n", t->name.c_str(),
                      t->df, t->ss, t->ms, t->f, t->p);
      out << buf;
    }
  }
  for (const auto& n : rep.notes) out << "  note: " << n << "\n";

  if (!o.csv_out.empty()) {
    std::ofstream f(o.csv_out);
    if (!f) throw std::runtime_error("cannot write '" + o.csv_out + "'");
    common::CsvWriter w(f);
    w.row({"texture", "water_content_pct", "penetration_speed_mm_min", "source", "surface_energy_j_m2",
           "pull_off_force_n", "adhesive_exp_n", "adhesive_sim_mean_n", "adhesive_sim_sd_n", "compressive_exp_n",
           "compressive_sim_mean_n", "compressive_sim_sd_n", "in_sample"});
    for (const auto& r : rep.rows)
      w.row({r.measured.texture, common::csv_number(r.measured.water_content_pct),
             common::csv_number(r.measured.penetration_speed_mm_min), r.measured.source,
             common::csv_number(r.tool.surface_energy_j_m2), common::csv_number(r.tool.pull_off_force_n),
             common::csv_number(r.measured.adhesive_n.mean), common::csv_number(r.adhesive_sim.mean),
             common::csv_number(r.adhesive_sim.sd), common::csv_number(r.measured.compressive_n.mean),
             common::csv_number(r.compressive_sim.mean), common::csv_number(r.compressive_sim.sd),
             rep.in_sample ? "yes" : "no"});
    out << "  per-condition CSV: " << o.csv_out << "\n";
  }
  return rep;
}

}  // namespace rig::calibration
