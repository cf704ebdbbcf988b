// bench_calibrate: a full calibration on a fresh temporary database (the shipped Table 10,
// twelve conditions), printing the wall time, the number of simulations and the fit.
//   bench_calibrate [--seeds 10] [--extraction-window-mm 10] [--threads N] [--db FILE]
// The goal: a ten-seed calibration (paper §2.6: ten beds per condition) in under 2 h on two cores.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "rig/calibration/workflows.hpp"

// Options, one run, one printed summary (~70 lines): a benchmark's main read top to bottom.
int main(int argc, char** argv) {
  CLI::App app{"Benchmark: full twelve-condition calibration of the twin against Table 10"};
  rig::calibration::CalibrateOptions o;
  o.seeds = 10;
  std::string db;
  bool keep = false;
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
