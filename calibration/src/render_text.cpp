// The text the commands print, from the structs their use cases return.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <string>

#include "rig/calibration/render.hpp"
#include "rig/sim/params.hpp"

namespace rig::calibration {
namespace {

void print_fit(std::ostream& out, const std::string& what, const std::vector<std::pair<std::string, common::FitMetrics>>& v) {
  char buf[256];
  for (const auto& [tex, m] : v) {
    std::snprintf(buf, sizeof buf, "  %-11s %-16s n=%2zu  R^2 = %7.4f  RMSE = %8.4f N  MAE = %8.4f N  MAPE = %6.2f %%\n",
                  what.c_str(), tex.empty() ? "overall" : tex.c_str(), m.n, m.r2, m.rmse, m.mae, m.mape_pct);
    out << buf;
  }
}

// Per phase: the measured curve against the seeds' mean, and the envelope's depth span.
void print_envelope_rmse(const TwinEnvelope& env, std::ostream& out) {
  char buf[320];
  out << "  curve RMSE against the seed-mean twin curve (" << kEnvelopeStep_mm
      << " mm depth grid; envelope = min..max over the seeds):\n";
  for (const auto& [name, e, r] : {std::tuple{"penetration", &env.penetration, &env.penetration_rmse},
                                   std::tuple{"extraction", &env.extraction, &env.extraction_rmse}}) {
    if (e->depth_mm.empty() || r->points == 0) {
      std::snprintf(buf, sizeof buf, "    %-11s  -  (no depth common to the measured curve and %zu seeds)\n", name,
                    e->curves);
    } else {
      double widest = 0;
      for (std::size_t i = 0; i < e->depth_mm.size(); ++i) widest = std::max(widest, e->max_n[i] - e->min_n[i]);
      std::snprintf(buf, sizeof buf,
                    "    %-11s %8.3f N over %zu measured points, %.1f-%.1f mm; envelope of %zu seeds at most %.3f N wide\n",
                    name, r->rmse_n, r->points, e->depth_mm.front(), e->depth_mm.back(), e->curves, widest);
    }
    out << buf;
  }
}

}  // namespace

void print_validation_row(const ValidationRow& r, double wall_s, std::ostream& out) {
  const auto& m = r.measured;
  char buf[320];
  // The prediction is the seed mean: its standard error says how well the twin knows it.
  using common::standard_error;
  std::snprintf(buf, sizeof buf,
                "  %-16s %4g %% @ %g mm/min: adhesion %.3f vs %.3f +- %.3f N (SE; SD %.3f), compression %.2f vs "
                "%.2f +- %.2f N (SE; SD %.2f), beta %.3f (%.0f s)\n",
                m.texture.c_str(), m.water_content_pct, m.penetration_speed_mm_min, m.adhesive_n.mean,
                r.adhesive_sim.mean, standard_error(r.adhesive_sim), r.adhesive_sim.sd, m.compressive_n.mean, r.compressive_sim.mean,
                standard_error(r.compressive_sim), r.compressive_sim.sd, r.tool.rate_exponent.value_or(0.0), wall_s);
  out << buf << std::flush;
}

void print_validation_summary(const ValidationReport& rep, std::ostream& out) {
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
}

void print_calibrate_header(const std::string& name, std::size_t conditions, const CalibrateOptions& o,
                            const common::TestMethod& method, std::ostream& out) {
  out << "calibrate '" << name << "': " << conditions << " conditions at " << o.speed_mm_min
      << " mm/min (" << method.name << "), " << o.seeds << " seeds each, " << describe_extraction(o.twin)
      << "; dgamma and f0 on " << (o.twin.apply_to == ApplyTo::soil ? "particle-particle and particle-tool" : "particle-tool")
      << " contacts"
      << "\n  bounds: surface energy " << o.search.bounds.surface_energy_min_j_m2 << ".."
      << o.search.bounds.surface_energy_max_j_m2 << " J/m^2, f0 " << o.search.bounds.pull_off_min_n << ".."
      << o.search.bounds.pull_off_max_n << " N; stop at " << 100 * o.search.rel_tol << " % or "
      << o.search.abs_tol_n << " N or " << o.search.noise_stop << " SE (with >= " << o.search.noise_stop_min_seeds
      << " seeds), at most " << o.search.max_evaluations_per_condition
      << " evaluations per condition\n";
  if (o.fit_compression)
    out << "  bed stiffness at every evaluation: the soil's shear modulus " << o.compression.shear_modulus_min_pa / 1e6 << ".."
        << o.compression.shear_modulus_max_pa / 1e6 << " MPa to the compressive peak (penetration replays, "
        << o.compression_extraction_window_mm << " mm of extraction), stop at " << 100 * o.compression.rel_tol
        << " % or " << o.compression.noise_stop << " SE, at most " << o.compression.max_evaluations_per_condition
        << " evaluations per condition\n";
  else
    out << "  compression not fitted (--no-fit-compression): the bed's stiffness stays at the twin's\n";
}

void print_compression_evaluation(std::size_t index, const CompressionFit& f, const CompressionEvaluation& e,
                               double total_wall_s, std::ostream& out) {
  char line[320];
  char at_speed[48] = "";
  if (f.target.speed_mm_min > 0)
    std::snprintf(at_speed, sizeof at_speed, " (%g mm/min's)", f.target.speed_mm_min);
  std::snprintf(line, sizeof line,
                "  [%zu] %s %g %%: bed G=%.3f MPa -> compression %.2f +- %.2f N (target%s %.2f, %+.1f %%) "
                "[%zu sims%s, %.1f s, total %.0f s]\n",
                index, f.target.texture.c_str(), f.target.water_content_pct, e.shear_modulus_pa / 1e6,
                e.compressive_mean_n, e.compressive_sd_n, at_speed, f.target.compressive_n,
                100.0 * (e.compressive_mean_n - f.target.compressive_n) / f.target.compressive_n, e.seeds,
                e.failures.empty() ? "" : (", " + std::to_string(e.failures.size()) + " failed").c_str(), e.wall_s,
                total_wall_s);
  out << line;
  for (const auto& why : e.failures) print_failure(why, out, "      ");
  out << std::flush;
}

void print_evaluation(std::size_t index, const ConditionFit& f, const Evaluation& e, double total_wall_s,
                      std::ostream& out) {
  char line[320];
  std::snprintf(line, sizeof line,
                "  [%zu] %s %g %%: dgamma=%.4f J/m^2 f0=%.4f N -> adhesion %.3f +- %.3f N (target %.3f, %+.1f %%), "
                "compression %.2f N [%zu sims%s, %.1f s, total %.0f s]\n",
                index, f.target.texture.c_str(), f.target.water_content_pct, e.surface_energy_j_m2,
                e.pull_off_force_n, e.adhesive_mean_n, e.adhesive_sd_n, f.target.adhesive_n,
                100.0 * (e.adhesive_mean_n - f.target.adhesive_n) / f.target.adhesive_n, e.compressive_mean_n,
                e.seeds, e.failures.empty() ? "" : (", " + std::to_string(e.failures.size()) + " failed").c_str(),
                e.wall_s, total_wall_s);
  out << line;
  for (const auto& why : e.failures) print_failure(why, out, "      ");
  out << std::flush;
}

void print_calibration_summary(const Calibration& c, double settle_wall_s, std::ostream& out) {
  char buf[512];
  out << "\n  texture          w %   dgamma J/m^2   f0 N    bed G MPa  A_exp N  A_sim N (SD)     err %   C_exp N  "
         "C_sim N (SD)     evals\n";
  for (const auto& k : c.conditions) {
    char bed[32] = "-";
    if (k.bed_shear_modulus_pa) std::snprintf(bed, sizeof bed, "%.3f", *k.bed_shear_modulus_pa / 1e6);
    std::string why;
    if (!k.converged) why += "  (adhesion: " + k.note + ")";
    if (k.bed_shear_modulus_pa && !k.compressive_converged) why += "  (compression: " + k.compression_note + ")";
    std::snprintf(buf, sizeof buf,
                  "  %-16s %4.0f   %8.4f   %8.4f   %8s   %7.3f  %7.3f (%5.3f)  %+6.2f   %7.2f  %7.2f (%5.2f)  %d+%d%s\n",
                  k.texture.c_str(), k.water_content_pct, k.surface_energy_j_m2, k.pull_off_force_n, bed,
                  k.adhesive_exp_n, k.adhesive_sim_mean_n, k.adhesive_sim_sd_n, 100 * k.rel_error, k.compressive_exp_n,
                  k.compressive_sim_mean_n, k.compressive_sim_sd_n, k.compression_evaluations, k.evaluations, why.c_str());
    out << buf;
  }
  std::snprintf(buf, sizeof buf,
                "\n  adhesion fit: R^2 = %.4f, RMSE = %.4f N, MAE = %.4f N, MAPE = %.2f %% (bar: R^2 >= 0.93, RMSE <= 0.1 N: %s)\n"
                "  compression (%s): R^2 = %.4f, RMSE = %.3f N, MAPE = %.2f %%\n"
                "  eq. 6 objective %.5f; %zu evaluations, %zu simulations (+%zu beds settled in %.0f s); wall %.1f s (%.2f h)\n",
                c.adhesion_fit.r2, c.adhesion_fit.rmse, c.adhesion_fit.mae, c.adhesion_fit.mape_pct,
                (c.adhesion_fit.r2 >= 0.93 && c.adhesion_fit.rmse <= 0.1) ? "met" : "NOT met",
                c.fits_compression ? "fitted by the bed stiffness" : "not fitted, paper §2.7", c.compression_fit.r2,
                c.compression_fit.rmse, c.compression_fit.mape_pct, c.objective, c.evaluations, c.simulations,
                c.beds_settled, settle_wall_s, c.wall_s, c.wall_s / 3600.0);
  out << buf;
  print_rate_summary(c, out);
  for (const auto& n : c.notes) out << "  note: " << n << "\n";
}

std::string describe_rate(const Calibration& c, const ToolParameters& tool, double speed_mm_min,
                          double cone_diameter_mm) {
  char b[320];
  if (c.speeds_mm_min.size() < 2 || !tool.rate_exponent) {
    std::snprintf(b, sizeof b,
                  "rate law: calibration at one speed (%g mm/min): beta not identified, 0 (the same compression at "
                  "every speed)",
                  c.penetration_speed_mm_min);
    return b;
  }
  sim::RateParams r;
  r.exponent = *tool.rate_exponent;
  r.reference_strain_rate_per_s = tool.rate_reference_strain_rate_per_s;
  r.acts_on = tool.rate_acts_on;
  std::string speeds;
  for (double v : c.speeds_mm_min) {
    char s[32];
    std::snprintf(s, sizeof s, "%s%g", speeds.empty() ? "" : ", ", v);
    speeds += s;
  }
  const bool outside = speed_mm_min < c.min_speed_mm_min() - 1e-6 || speed_mm_min > c.max_speed_mm_min() + 1e-6;
  std::snprintf(b, sizeof b, "rate law: calibrated at %s mm/min, beta = %.3f: %s x %.3f at %g mm/min%s",
                speeds.c_str(), r.exponent,
                r.acts_on == sim::RateLaw::soil_stiffness ? "G in the penetration" : "the compressive force",
                r.factor(speed_mm_min, cone_diameter_mm), speed_mm_min,
                outside ? " (outside the calibrated speeds: extrapolated)" : "");
  return b;
}

void print_rate_summary(const Calibration& c, std::ostream& out) {
  if (c.speeds_mm_min.size() < 2) return;
  char buf[512];
  if (c.rate_acts_on == sim::RateLaw::soil_stiffness)
    out << "\n  rate law G_pen = G (v/v_ref)^beta in the penetration (v_ref " << c.penetration_speed_mm_min
        << " mm/min); per condition, measured compression and the twin's at each speed's fitted G:\n";
  else
    out << "\n  rate law F = F_twin (v/v_ref)^beta on the compressive force (v_ref " << c.penetration_speed_mm_min
        << " mm/min); per condition, measured compression and the twin's at G times each speed's factor:\n";
  out << "  texture          w %   speeds mm/min   C_exp N           C_sim N (SE)                 ratio exp   G MPa"
         "            beta   [95 % CI]\n";
  for (const auto& k : c.conditions) {
    if (!k.rate) continue;
    const auto& r = *k.rate;
    std::string speeds, cexp, csim, gs;
    for (std::size_t i = 0; i < r.speeds_mm_min.size(); ++i) {
      char b[64];
      const char* sep = i ? " / " : "";
      std::snprintf(b, sizeof b, "%s%g", sep, r.speeds_mm_min[i]);
      speeds += b;
      std::snprintf(b, sizeof b, "%s%.1f", sep, r.compressive_exp_n[i]);
      cexp += b;
      std::snprintf(b, sizeof b, "%s%.1f (%.1f)", sep, r.compressive_sim_mean_n[i], r.compressive_sim_se_n[i]);
      csim += b;
      std::snprintf(b, sizeof b, "%s%.2f", sep, r.shear_modulus_pa[i] / 1e6);
      gs += b;
    }
    // The ratio of the reference speed's measured compression to the slowest speed's.
    double ratio = 0;
    if (r.compressive_exp_n.size() >= 2) {
      std::size_t slow = 0;
      for (std::size_t i = 1; i < r.speeds_mm_min.size(); ++i)
        if (r.speeds_mm_min[i] < r.speeds_mm_min[slow]) slow = i;
      ratio = r.compressive_exp_n.front() / r.compressive_exp_n[slow];
    }
    std::snprintf(buf, sizeof buf, "  %-16s %4.0f   %-14s  %-16s  %-27s  %5.2f       %-15s  %.3f  [%.3f, %.3f]%s%s\n",
                  k.texture.c_str(), k.water_content_pct, speeds.c_str(), cexp.c_str(), csim.c_str(), ratio, gs.c_str(),
                  r.exponent, r.ci_low, r.ci_high, r.note.empty() ? "" : "  ", r.note.c_str());
    out << buf;
  }
  for (const auto& m : c.mapping) {
    if (m.pooled_rate_conditions == 0) continue;
    std::snprintf(buf, sizeof buf,
                  "  %s pooled: beta = %.3f +- %.3f (SE), 95 %% CI [%.3f, %.3f], over %zu conditions; between them SD "
                  "%.3f\n",
                  m.texture.c_str(), m.pooled_rate_exponent, m.pooled_rate_se, m.pooled_rate_ci_low,
                  m.pooled_rate_ci_high, m.pooled_rate_conditions, m.pooled_rate_between_sd);
    out << buf;
  }
}

void print_replay_summary(const ReplayReport& rep, std::size_t runs, double wall_s, std::ostream& out) {
  char buf[400];
  auto err = [](double sim, double exp) { return exp != 0 ? 100.0 * (sim - exp) / exp : 0.0; };
  out << "\n                     measured      twin: seed mean +- SE (SD), n=" << runs << "   error\n";
  std::snprintf(buf, sizeof buf, "  compressive  N   %9.3f      %9.3f +- %-7.3f (%7.3f)     %+8.3f N (%+.1f %%)\n",
                rep.measured.compressive_n, rep.compressive_sim.mean, common::standard_error(rep.compressive_sim),
                rep.compressive_sim.sd, rep.compressive_sim.mean - rep.measured.compressive_n,
                err(rep.compressive_sim.mean, rep.measured.compressive_n));
  out << buf;
  std::snprintf(buf, sizeof buf, "  adhesive     N   %9.3f      %9.3f +- %-7.3f (%7.3f)     %+8.3f N (%+.1f %%)\n",
                rep.measured.adhesive_n, rep.adhesive_sim.mean, common::standard_error(rep.adhesive_sim),
                rep.adhesive_sim.sd, rep.adhesive_sim.mean - rep.measured.adhesive_n,
                err(rep.adhesive_sim.mean, rep.measured.adhesive_n));
  out << buf;
  std::snprintf(buf, sizeof buf, "  curve RMSE over displacement: %.3f +- %.3f N (per seed: force interpolated at each "
                "measured displacement, phase by phase)\n  %zu simulations stored (runs %lld..%lld), wall %.1f s\n",
                rep.curve_rmse_n.mean, rep.curve_rmse_n.sd, runs,
                rep.run_ids.empty() ? 0LL : static_cast<long long>(rep.run_ids.front()),
                rep.run_ids.empty() ? 0LL : static_cast<long long>(rep.run_ids.back()), wall_s);
  out << buf;
  print_envelope_rmse(rep.envelope, out);
}

}  // namespace rig::calibration
