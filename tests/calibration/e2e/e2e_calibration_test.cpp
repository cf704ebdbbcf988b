// End to end on a fresh database, through the `rig` executable:
//   rig import-reference && rig calibrate --speed 50 --speed 500 && rig validate && rig report
// and the bar: simulated adhesion matches Tables 10 and 11 (their mean per condition) with
// R² >= 0.93 and RMSE <= 0.1 N across the twelve conditions (the paper's own figures), the
// compressive peak (the bed's stiffness fitted first) with R² >= 0.8, and a rate law per
// condition from the compression at both speeds.
// Cost control (stated, not hidden): RIG_E2E_SEEDS seeds (default 2) instead of the
// benchmark's ten. The twin runs `rig calibrate`'s default extraction: the first 10 mm of
// the pull-out at ×10 (50 mm/min), the largest speed-up validated as quasi-static
// (calibration/workflows.hpp); RIG_E2E_SPEEDUP=1 runs the real 5 mm/min (about 8 times
// dearer per evaluation).
// The search stops at 5 % (RIG_E2E_TOLERANCE) instead of the default 2 %: two seeds know
// their mean adhesion only to about 5-15 % (one standard error, from the seeds' SD in this
// test's own log), so below 5 % the search spends its budget chasing seed noise (44
// evaluations at 2 %; in that log 8 of the 12 conditions were within 5 % after 18 evaluations
// instead of 30). 5 % everywhere still meets the bar with room: 5 %
// of Table 10's rms adhesion (1.39 N) is an RMSE of 0.069 N, R² >= 0.99.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <map>
#include <string>

#include "rig/db/store.hpp"
#include "rig/test/files.hpp"
#include "rig/calibration/rate_fit.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/sim/params.hpp"

namespace fs = std::filesystem;
using rig::test::read_file;
using rig::test::run_logged;

namespace {

std::string env_or(const char* k, const char* d) {
  const char* v = std::getenv(k);
  return v && *v ? v : d;
}

}  // namespace

TEST(EndToEnd, ImportCalibrateValidateReportMeetsTheBar) {
  const fs::path dir = fs::temp_directory_path() / ("rig_e2e_cal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db = dir / "fresh.db", log = dir / "log.txt";
  const std::string rig = std::string(RIG_EXE) + " --db " + db.string();
  const std::string seeds = env_or("RIG_E2E_SEEDS", "2"), speedup = env_or("RIG_E2E_SPEEDUP", "10");
  const std::string tolerance = env_or("RIG_E2E_TOLERANCE", "0.05");
  const std::string speed_opts =
      " --extraction-speedup " + speedup + (std::stod(speedup) > rig::sim::kQuasiStaticSpeedupMax ? " --allow-unvalidated-speedup" : "");
  ASSERT_EQ(run_logged(rig + " import-reference", log), 0) << read_file(log);
  ASSERT_EQ(run_logged(rig + " calibrate --speed 50 --speed 500 --seeds " + seeds + " --tolerance " + tolerance + speed_opts + " --name e2e", log), 0) << read_file(log);
  // Both tables are the calibration's own series: `rig validate` gives the in-sample figures
  // (no held-out series on a fresh database).
  ASSERT_EQ(run_logged(rig + " validate --csv " + (dir / "validate.csv").string(), log), 0) << read_file(log);
  ASSERT_EQ(run_logged(rig + " report --out " + (dir / "report").string(), log), 0) << read_file(log);
  std::cout << read_file(log);

  auto store = rig::db::Store::open(db.string(), rig::db::OpenMode::read_only);
  const auto cal = rig::calibration::load_calibration(store);
  EXPECT_EQ(cal.name, "e2e");
  EXPECT_DOUBLE_EQ(cal.extraction_speedup, std::stod(speedup));
  EXPECT_NE(read_file(log).find("over the first 10 mm"), std::string::npos);
  EXPECT_DOUBLE_EQ(cal.pull_off_min_n, rig::calibration::default_calibration_search().bounds.pull_off_min_n);
  ASSERT_EQ(cal.conditions.size(), 12u);
  EXPECT_GE(cal.adhesion_fit.r2, 0.93);
  EXPECT_LE(cal.adhesion_fit.rmse, 0.1);
  EXPECT_TRUE(cal.fits_compression);
  EXPECT_GE(cal.compression_fit.r2, 0.8);
  // Both speeds: Tables 10 and 11 give every condition a β, the mapping pools it per texture.
  EXPECT_EQ(cal.speeds_mm_min, (std::vector<double>{50, 500}));
  for (const auto& k : cal.conditions) {
    ASSERT_TRUE(k.rate) << k.texture << " " << k.water_content_pct;
    EXPECT_GE(k.rate->exponent, 0.0);
    EXPECT_LE(k.rate->exponent, rig::calibration::kMaxRateExponent);
    EXPECT_LE(k.rate->ci_low, k.rate->exponent);
    EXPECT_GE(k.rate->ci_high, k.rate->exponent);
    ASSERT_EQ(k.rate->compressive_exp_n.size(), 2u);
    // The slower speed's compression is fitted like the reference's (5 % tolerance, budget).
    EXPECT_NEAR(k.rate->compressive_sim_mean_n[1] / k.rate->compressive_exp_n[1], 1.0, 0.25) << k.texture << " "
                                                                                              << k.water_content_pct;
  }
  for (const auto& m : cal.mapping) {
    EXPECT_EQ(m.pooled_rate_conditions, 4u) << m.texture;
    // Tables 10/11: 500/50 = 1.2-2.6 per condition; β pooled per texture is positive.
    EXPECT_GT(m.pooled_rate_exponent, 0.0) << m.texture;
  }
  // Δγ monotone non-decreasing in water content per texture, within the default bounds.
  std::map<std::string, std::map<double, double>> dg;
  for (const auto& k : cal.conditions) {
    dg[k.texture][k.water_content_pct] = k.surface_energy_j_m2;
    EXPECT_GE(k.pull_off_force_n, cal.pull_off_min_n);  // the default bounds (workflows.hpp)
    EXPECT_LE(k.pull_off_force_n, cal.pull_off_max_n);
    ASSERT_TRUE(k.bed_shear_modulus_pa.has_value()) << k.texture << " " << k.water_content_pct;
    EXPECT_GE(*k.bed_shear_modulus_pa, cal.bed_shear_modulus_min_pa);
    EXPECT_LE(*k.bed_shear_modulus_pa, cal.bed_shear_modulus_max_pa);
    // The chosen point's stored runs: every seed, less any that failed (left out of the mean).
    EXPECT_GE(k.run_ids.size(), 1u);
    EXPECT_LE(k.run_ids.size(), static_cast<std::size_t>(std::stoi(seeds)));
  }
  for (const auto& [tex, m] : dg) {
    double prev = 0;
    for (const auto& [w, v] : m) {
      EXPECT_GE(v, prev) << tex << " " << w;
      EXPECT_GE(v, 0.1);
      EXPECT_LE(v, 1.0);
      prev = v;
    }
  }
  EXPECT_EQ(cal.simulations + cal.failed_runs, cal.evaluations * static_cast<std::size_t>(std::stoi(seeds)));
  EXPECT_LE(cal.failed_runs * 20, cal.simulations) << "more than 5 % of the twin runs failed";
  // The runs are stored, the report has the paper-shaped tables and figures.
  EXPECT_GE(store.list_simulation_runs().size(), cal.simulations);
  for (const char* f : {"table10_measured_forces.csv", "table12_surface_energy.csv", "table13_pull_off_force.csv",
                        "fig7_adhesion_calibration.svg", "rate_law.csv", "index.html"})
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  const std::string t13 = read_file(dir / "report" / "table13_pull_off_force.csv");
  EXPECT_NE(t13.find("sandy clay loam,20,"), std::string::npos);
  EXPECT_NE(read_file(log).find("in-sample"), std::string::npos);  // 500 mm/min: Table 10, the calibration's own
  fs::remove_all(dir);
}
