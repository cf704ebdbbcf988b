// `rig calibrate --fit-compression` through the executable on a fresh database, kept cheap
// (one texture, one seed, short budgets, 1 mm of extraction): the bed cohesion is searched
// on the compressive peak first, stored per condition within its bounds, mapped in water
// content, and the cone's Δγ and f0 stay on the tool.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "rig/calibration/twin_params.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/db/store.hpp"
#include "rig/test/files.hpp"

namespace fs = std::filesystem;
using rig::test::read_file;
using rig::test::run_logged;

namespace {

}  // namespace

TEST(EndToEnd, FitCompressionStoresTheBedCohesionPerConditionAndKeepsTheConesValuesOnTheTool) {
  const fs::path dir = fs::temp_directory_path() / ("rig_e2e_fitc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db = dir / "fresh.db", log = dir / "log.txt";
  const std::string rig = std::string(RIG_EXE) + " --db " + db.string();
  ASSERT_EQ(run_logged(rig + " import-reference", log), 0) << read_file(log);
  // --apply-to soil contradicts the fit (the soil contacts get the bed's own f0): refused.
  EXPECT_EQ(run_logged(rig + " calibrate --fit-compression --apply-to soil --texture loam --seeds 1 --name bad", log) != 0,
            true);
  EXPECT_NE(read_file(log).find("--apply-to tool"), std::string::npos) << read_file(log);
  ASSERT_EQ(run_logged(rig + " calibrate --fit-compression --texture loam --seeds 1 --max-evals 1 --max-cohesion-evals 2 "
                      "--extraction-window-mm 1 --bed-f0-min -12 --name fitc",
                log),
            0)
      << read_file(log);
  const std::string out = read_file(log);
  EXPECT_NE(out.find("bed cohesion first"), std::string::npos) << out;
  EXPECT_NE(out.find("compression (fitted by the bed cohesion)"), std::string::npos) << out;

  auto store = rig::db::Store::open(db.string(), rig::db::OpenMode::read_only);
  const auto cal = rig::calibration::load_calibration(store, "fitc");
  EXPECT_TRUE(cal.fits_compression);
  EXPECT_EQ(cal.applies_to, rig::calibration::ApplyTo::tool);
  EXPECT_DOUBLE_EQ(cal.bed_pull_off_min_n, -12);
  ASSERT_EQ(cal.conditions.size(), 4u);
  for (const auto& k : cal.conditions) {
    ASSERT_TRUE(k.bed_pull_off_force_n.has_value()) << k.water_content_pct;
    EXPECT_GE(*k.bed_pull_off_force_n, -12.0);
    EXPECT_LE(*k.bed_pull_off_force_n, -0.01);
    EXPECT_GE(k.cohesion_evaluations, 1);
    EXPECT_LE(k.cohesion_evaluations, 2);
    EXPECT_GT(k.compressive_sim_mean_n, 0);
  }
  // What replay and validate build from it: the bed's f0 on the soil's contacts, the cone's on the tool.
  const auto p = cal.at("loam", 20);
  ASSERT_TRUE(p.bed_pull_off_force_n.has_value());
  auto twin = rig::calibration::tool_only_twin();
  const auto params = rig::calibration::twin_params_for("loam", twin, p);
  EXPECT_DOUBLE_EQ(params.particle_particle.pull_off_force_n, *cal.condition("loam", 20)->bed_pull_off_force_n);
  EXPECT_DOUBLE_EQ(params.particle_tool.pull_off_force_n, cal.condition("loam", 20)->pull_off_force_n);
  fs::remove_all(dir);
}
