// bench_calibrate: a full calibration on a fresh temporary database (the shipped Tables 10 and
// 11, twelve conditions), printing the wall time, the number of simulations and the fit.
//   bench_calibrate [--speed 500 [--speed 50]] [--seeds 10] [--extraction-window-mm 10] [--threads N] [--db FILE]
// The goal: a ten-seed calibration (paper §2.6: ten beds per condition) in under 2 h on two cores.
// With two speeds it then replays every condition's penetration at each slower speed at that
// speed, with the calibrated G and β (the law as `rig replay` applies it), on the same seeds:
// the twin's compression there against the measured, and the measured 500/50 ratio beside the
// twin's. The calibration itself fits the slower speed's G on replays at the reference speed
// (rate-independent skeleton); this check is what makes that assumption visible.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "rig/calibration/twin_setup.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/common/descriptive.hpp"
#include "rig/common/fit_metrics.hpp"
#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"
#include "rig/common/specimen.hpp"

namespace {

// The penetration of every calibrated condition at each slower speed, replayed at that speed
// with the calibration's G and β (penetration and hold, 0.1 mm of the extraction), on the
// calibration's seeds: compression against the measured, and the ratios.
void check_at_own_speed(const rig::calibration::Calibration& c, const rig::calibration::CalibrateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  rig::calibration::TwinOptions twin = o.twin;
  twin.extraction_window_mm = 0.1;
  const auto seeds = rig::calibration::seed_list(o.seeds, o.first_seed);
  std::printf("\n  each slower speed replayed at its own speed with the calibrated G and beta (%zu seeds, the "
              "calibration's):\n  texture          w %%   beta   v mm/min  C_exp N  C_twin N (SE)    err %%   "
              "ratio exp  ratio twin (SE)\n",
              seeds.size());
  std::vector<double> errs, measured, twin_mean;
  for (const auto& k : c.conditions) {
    if (!k.rate) continue;
    const auto tool = c.at(k.texture, k.water_content_pct);
    const auto spec = rig::common::reference_specimen(k.texture, k.water_content_pct);
    for (std::size_t i = 1; i < k.rate->speeds_mm_min.size(); ++i) {
      const double v = k.rate->speeds_mm_min[i];
      const auto batch = rig::calibration::run_condition(k.texture, spec, rig::common::paper_method_at_speed(v), twin,
                                                         tool, seeds);
      std::vector<double> comp;
      for (const auto& r : batch.runs) comp.push_back(r.peaks.compressive_n);
      const auto sc = rig::common::summarize(comp);
      const double mean = sc.mean, se = rig::common::standard_error(sc);
      const double exp = k.rate->compressive_exp_n[i];
      const double ratio_exp = k.rate->compressive_exp_n[0] / exp;
      const double ref = k.compressive_sim_mean_n;
      // The ratio's SE from both seed means' relative SEs (the same beds: an upper bound).
      const double ratio = ref / mean;
      const double ratio_se =
          ratio * std::hypot(k.rate->compressive_sim_se_n.empty() ? 0.0 : k.rate->compressive_sim_se_n[0] / ref, se / mean);
      errs.push_back(100.0 * (mean - exp) / exp);
      measured.push_back(exp);
      twin_mean.push_back(mean);
      std::printf("  %-16s %4.0f   %.3f  %6g   %7.2f  %7.2f (%5.2f)  %+6.1f   %5.2f      %5.2f (%4.2f)%s\n",
                  k.texture.c_str(), k.water_content_pct, k.rate->exponent, v, exp, mean, se, errs.back(), ratio_exp,
                  ratio, ratio_se, batch.failed.empty() ? "" : "  (runs failed)");
    }
  }
  double mape = 0;
  for (double e : errs) mape += std::abs(e);
  if (!errs.empty()) mape /= static_cast<double>(errs.size());
  const double r2 = measured.size() >= 2 ? rig::common::fit_metrics(measured, twin_mean).r2 : 0.0;
  std::printf("  at their own speed: compressive R^2 %.4f, MAPE %.2f %% over %zu conditions (%.0f s)\n", r2, mape,
              errs.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

// The fit at each calibrated speed against its own table: compression at the speed's fitted
// G, adhesion of the twin (one extraction for every speed) against that speed's measured.
void print_fit_per_speed(const rig::calibration::Calibration& c) {
  if (c.speeds_mm_min.size() < 2) return;
  for (double v : c.speeds_mm_min) {
    std::vector<double> ce, cs, ae, as;
    for (const auto& k : c.conditions) {
      if (!k.rate) continue;
      for (std::size_t i = 0; i < k.rate->speeds_mm_min.size(); ++i)
        if (k.rate->speeds_mm_min[i] == v) {
          ce.push_back(k.rate->compressive_exp_n[i]);
          cs.push_back(k.rate->compressive_sim_mean_n[i]);
          ae.push_back(k.rate->adhesive_exp_n[i]);
          as.push_back(k.adhesive_sim_mean_n);
        }
    }
    if (ce.size() < 2) continue;
    const auto fc = rig::common::fit_metrics(ce, cs), fa = rig::common::fit_metrics(ae, as);
    // On the compressive resistance, a slower speed's compression is β's own fit (exact with
    // two speeds): its check is the replay at its own speed, below.
    const bool by_beta = v != c.penetration_speed_mm_min && c.rate_acts_on == rig::sim::RateLaw::compressive_resistance;
    std::printf("  at %g mm/min (%zu conditions): compression R^2 = %.4f, MAPE = %.2f %% (bar: >= 0.90, <= 8 %%%s); "
                "adhesion R^2 = %.4f, RMSE = %.4f N (bar: >= 0.93, <= 0.10 N)\n",
                v, ce.size(), fc.r2, fc.mape_pct, by_beta ? "; beta's own fit, see its own speed below" : "", fa.r2,
                fa.rmse);
  }
}

}  // namespace

// Options, one run, one printed summary (~70 lines): a benchmark's main read top to bottom.
int main(int argc, char** argv) {
  CLI::App app{"Benchmark: full twelve-condition calibration of the twin against Tables 10 and 11"};
  rig::calibration::CalibrateOptions o;
  o.seeds = 10;
  std::string db;
  bool keep = false;
  std::vector<double> speeds{500};
  bool check_speeds = true;
  app.add_option("--speed", speeds, "calibration speeds, mm/min (repeated: --speed 50 --speed 500; the fastest is the "
                                    "reference)")->capture_default_str();
  app.add_flag("--check-speeds,!--no-check-speeds", check_speeds,
               "with two speeds, replay each condition's penetration at the slower speeds at their own speed (default)");
  app.add_option("--adhesion-target", o.adhesion_target, "with two speeds, what dgamma and f0 fit: reference or mean")
      ->transform(CLI::CheckedTransformer(rig::calibration::CalibrateOptions::adhesion_target_names(), CLI::ignore_case));
  app.add_option("--seeds", o.seeds, "seeds per evaluation")->capture_default_str();
  app.add_option("--extraction-speedup", o.twin.extraction_speedup, "quasi-static extraction speed-up (1 = real; default: calibrate's 10)")
      ->capture_default_str();
  app.add_flag("--allow-unvalidated-speedup", o.twin.allow_unvalidated_speedup,
               "allow a speed-up that is not validated as quasi-static (above 10)");
  app.add_option("--extraction-window-mm", o.twin.extraction_window_mm,
                 "replay only the first MM of the extraction (default: calibrate's 10 mm; 0 = whole stroke)");
  app.add_option("--dgamma-max", o.search.bounds.surface_energy_max_j_m2, "upper bound of the surface energy, J/m^2")
      ->capture_default_str();
  app.add_option("--f0-min", o.search.bounds.pull_off_min_n, "lower bound of the pull-off force, N")
      ->capture_default_str();
  app.add_flag("--fit-compression,!--no-fit-compression", o.fit_compression,
               "fit the compressive peak by the bed's stiffness first (default)");
  app.add_option("--threads", o.twin.threads, "threads (<= 0: all cores)")->capture_default_str();
  app.add_option("--max-evals", o.search.max_evaluations_per_condition, "evaluations per condition at most")
      ->capture_default_str();
  app.add_option("--texture", o.textures, "only these textures (default: all three)");
  app.add_option("--db", db, "database file (default: a fresh one in the temp directory, removed afterwards)");
  app.add_flag("--keep", keep, "keep the temporary database");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    const bool temp = db.empty();
    if (temp)
      db = (std::filesystem::temp_directory_path() / ("bench_calibrate_" + std::to_string(::getpid()) + ".db")).string();
    auto store = rig::db::Store::open(db);
    rig::calibration::import_reference(store, {}, std::cout);
    o.name = "bench";
    o.set_speeds(speeds);
    const auto t0 = std::chrono::steady_clock::now();
    const auto c = rig::calibration::run_calibration(store, o, std::cout);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The twin options as the calibration recorded them (its window default applied).
    const auto c_twin = rig::calibration::options_from_overlay_json(c.params_overlay_json, c.extraction_speedup);
    std::printf("\nbench_calibrate: %zu conditions, %zu seeds/evaluation, %s, %u hardware threads\n"
                "  wall time %.1f s (%.2f h; goal < 2 h), %zu evaluations, %zu simulations, %zu beds settled\n"
                "  %.1f s per simulation (wall, all threads)\n"
                "  adhesion fit R^2 = %.4f, RMSE = %.4f N (bar: R^2 >= 0.93, RMSE <= 0.1 N)\n"
                "  compression fit R^2 = %.4f, RMSE = %.2f N, MAPE = %.2f %% (bar: R^2 >= 0.90, MAPE <= 8 %%)\n",
                c.conditions.size(), o.seeds, rig::calibration::describe_extraction(c_twin).c_str(), std::thread::hardware_concurrency(), wall,
                wall / 3600.0, c.evaluations, c.simulations, c.beds_settled,
                c.simulations ? wall / static_cast<double>(c.simulations) : 0.0, c.adhesion_fit.r2, c.adhesion_fit.rmse,
                c.compression_fit.r2, c.compression_fit.rmse, c.compression_fit.mape_pct);
    // Seed-to-seed spread of the compressive peak per condition (CV over the seeds).
    std::printf("  compressive peak CV over seeds:");
    for (const auto& k : c.conditions)
      std::printf(" %s %g%% %.0f%%;", k.texture.c_str(), k.water_content_pct,
                  k.compressive_sim_mean_n > 0 ? 100.0 * k.compressive_sim_sd_n / k.compressive_sim_mean_n : 0.0);
    std::printf("\n");
    print_fit_per_speed(c);
    if (check_speeds && !o.other_speeds_mm_min.empty()) check_at_own_speed(c, o);
    if (temp && !keep) {
      std::filesystem::remove(db);
      std::filesystem::remove(db + "-wal");
      std::filesystem::remove(db + "-shm");
    } else {
      std::printf("  database: %s\n", db.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_calibrate: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
