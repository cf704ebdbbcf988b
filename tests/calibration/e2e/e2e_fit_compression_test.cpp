// `rig calibrate` through the executable on a fresh database, kept cheap (one texture, one
// seed, short budgets, 1 mm of extraction): the bed's stiffness is searched on the
// compressive peak first, stored per condition within its bounds and mapped in water
// content; replays build the twin with it. `--no-fit-compression` leaves the stiffness alone.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>

#include "rig/calibration/twin_params.hpp"
#include "rig/calibration/workflows.hpp"
#include "rig/db/store.hpp"
#include "rig/test/files.hpp"

namespace fs = std::filesystem;
using rig::test::read_file;
using rig::test::run_logged;

TEST(EndToEnd, CalibrateFitsTheBedStiffnessPerConditionAndReplaysUseIt) {
  const fs::path dir = fs::temp_directory_path() / ("rig_e2e_fitc_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db = dir / "fresh.db", log = dir / "log.txt";
  const std::string rig = std::string(RIG_EXE) + " --db " + db.string();
  ASSERT_EQ(run_logged(rig + " import-reference", log), 0) << read_file(log);
  // A bound that is no modulus is refused before anything runs.
  EXPECT_EQ(WEXITSTATUS(run_logged(rig + " calibrate --texture loam --seeds 1 --bed-g-min 0 --name bad", log)), 2) << read_file(log);
  EXPECT_NE(read_file(log).find("--bed-g-min"), std::string::npos) << read_file(log);
  ASSERT_EQ(run_logged(rig + " calibrate --texture loam --seeds 1 --max-evals 1 --max-compression-evals 2 "
                      "--extraction-window-mm 1 --bed-g-max 2e7 --name fitc",
                log),
            0)
      << read_file(log);
  const std::string out = read_file(log);
  EXPECT_NE(out.find("bed stiffness at every evaluation"), std::string::npos) << out;
  EXPECT_NE(out.find("compression (fitted by the bed stiffness)"), std::string::npos) << out;

  auto store = rig::db::Store::open(db.string(), rig::db::OpenMode::read_only);
  const auto cal = rig::calibration::load_calibration(store, "fitc");
  EXPECT_TRUE(cal.fits_compression);
  EXPECT_DOUBLE_EQ(cal.bed_shear_modulus_max_pa, 2e7);
  ASSERT_EQ(cal.conditions.size(), 4u);
  for (const auto& k : cal.conditions) {
    ASSERT_TRUE(k.bed_shear_modulus_pa.has_value()) << k.water_content_pct;
    EXPECT_GE(*k.bed_shear_modulus_pa, cal.bed_shear_modulus_min_pa);
    EXPECT_LE(*k.bed_shear_modulus_pa, 2e7);
    EXPECT_GE(k.compression_evaluations, 1);  // one adhesion evaluation, at most 2 penetration replays
    EXPECT_LE(k.compression_evaluations, 2);
    EXPECT_GT(k.compressive_sim_mean_n, 0);
  }
  // What replay and validate build from it: the condition's stiffness, the cone's values.
  const auto p = cal.at("loam", 20);
  ASSERT_TRUE(p.bed_shear_modulus_pa.has_value());
  rig::calibration::TwinOptions twin;
  twin.apply_to = cal.applies_to;
  const auto params = rig::calibration::twin_params_for("loam", twin, p);
  EXPECT_DOUBLE_EQ(params.soil.shear_modulus_pa, *cal.condition("loam", 20)->bed_shear_modulus_pa);
  EXPECT_DOUBLE_EQ(params.particle_tool.pull_off_force_n, cal.condition("loam", 20)->pull_off_force_n);

  // Adhesion only: no stiffness stored, the twin's own kept.
  ASSERT_EQ(run_logged(rig + " calibrate --texture loam --seeds 1 --max-evals 1 --extraction-window-mm 1 "
                      "--no-fit-compression --no-activate --name plain",
                log),
            0)
      << read_file(log);
  EXPECT_NE(read_file(log).find("compression not fitted"), std::string::npos) << read_file(log);
  auto store2 = rig::db::Store::open(db.string(), rig::db::OpenMode::read_only);
  const auto plain = rig::calibration::load_calibration(store2, "plain");
  EXPECT_FALSE(plain.fits_compression);
  for (const auto& k : plain.conditions) EXPECT_FALSE(k.bed_shear_modulus_pa.has_value());
  fs::remove_all(dir);
}
