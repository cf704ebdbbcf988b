// A twin run as a campaign task: the task file round-trips, a result run in this process and
// through the `rig sim task` worker are bit-identical (and equal the in-memory bed path the
// local calibration takes), and bad result files and unwritable folders are refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "rig/campaign/atomic_file.hpp"
#include "rig/campaign/executor.hpp"
#include "rig/campaign/slurm_executor.hpp"
#include "rig/campaign/task.hpp"
#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"

namespace {

namespace fs = std::filesystem;
using rig::campaign::Task;

// A cheap run (about a second): coarse beds, a longer step, 0.5 mm of the extraction.
Task cheap_task(std::uint64_t seed) {
  Task t;
  t.bed_params = rig::sim::TwinParams::named("cohesive");
  t.bed_params.set("bed.particle_radius_m", "0.008");
  t.bed_params.set("numerics.rayleigh_fraction", "0.5");
  t.bed_params.set("replay.extraction_window_mm", "0.5");
  t.run_params = t.bed_params;
  t.run_params.set("particle_tool.surface_energy_j_m2", "0.6");
  t.run_params.set("particle_tool.pull_off_force_n", "-0.3");
  t.specimen = rig::common::reference_specimen("loam", 20);
  t.method = rig::common::paper_method_at_speed(500);
  t.seed = seed;
  t.label = "loam 20 % seed " + std::to_string(seed);
  return t;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_run(const rig::sim::TwinRun& a, const rig::sim::TwinRun& b) {
  EXPECT_TRUE(same_bits(a.peaks.compressive_n, b.peaks.compressive_n)) << a.peaks.compressive_n << " " << b.peaks.compressive_n;
  EXPECT_TRUE(same_bits(a.peaks.adhesive_n, b.peaks.adhesive_n)) << a.peaks.adhesive_n << " " << b.peaks.adhesive_n;
  EXPECT_TRUE(same_bits(a.peaks.adhesive_at_mm, b.peaks.adhesive_at_mm));
  EXPECT_TRUE(same_bits(a.peaks.extraction_work_j, b.peaks.extraction_work_j));
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) ASSERT_TRUE(same_bits(a.curve[i].force_n, b.curve[i].force_n)) << i;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("rig-campaign-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(CampaignTask, JsonRoundTripKeepsTheHash) {
  const Task t = cheap_task(3);
  const Task back = rig::campaign::task_from_json(rig::campaign::task_json(t), "t.json");
  EXPECT_EQ(rig::campaign::task_json(back), rig::campaign::task_json(t));
  EXPECT_EQ(rig::campaign::task_hash(back), rig::campaign::task_hash(t));
  EXPECT_NE(rig::campaign::task_hash(cheap_task(4)), rig::campaign::task_hash(t));
}

TEST(CampaignTask, WorkerInProcessAndInMemoryBedsAreBitIdentical) {
  TempDir dir;
  const Task t = cheap_task(2);
  const auto in_process = rig::campaign::run_task(t);
  ASSERT_TRUE(in_process.ok) << in_process.error;

  const std::string in = (dir.path / "task.json").string(), out = (dir.path / "result.json").string();
  rig::campaign::write_file_atomic(in, rig::campaign::task_json(t));
  ASSERT_EQ(std::system((std::string(RIG_EXE) + " sim task " + in + " " + out).c_str()), 0);
  const auto worker = rig::campaign::result_from_json(rig::campaign::read_file(out), out, rig::campaign::task_hash(t));
  ASSERT_TRUE(worker.ok) << worker.error;
  expect_same_run(in_process.run, worker.run);

  // The local calibration's path: one settled bed per seed, the tool parameters replayed on it.
  const std::uint64_t seeds[] = {t.seed};
  const auto beds = rig::sim::settle_beds(t.bed_params, t.specimen, seeds, 1);
  const auto batch = rig::sim::try_run_on_beds(beds, t.run_params, t.method, 1);
  ASSERT_EQ(batch.runs.size(), 1u);
  expect_same_run(batch.runs[0], worker.run);
}

TEST(CampaignTask, MalformedOrForeignResultsAreRefusedNamingTheFile) {
  try {
    rig::campaign::result_from_json("{\"format\": \"rig-task-res", "camp/results/ab.json");
    FAIL() << "a partial result was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'camp/results/ab.json' refused"), std::string::npos) << e.what();
  }
  rig::campaign::TaskResult r;
  r.task_hash = "0123";
  EXPECT_THROW(rig::campaign::result_from_json(rig::campaign::result_json(r), "x.json", "4567"), std::runtime_error);
  EXPECT_NO_THROW(rig::campaign::result_from_json(rig::campaign::result_json(r), "x.json", "0123"));
}

TEST(CampaignSlurm, UnwritableFolderIsRefusedBeforeSubmitting) {
  rig::campaign::SlurmConfig c;
  c.campaign_root = "/dev/null/campaigns";
  try {
    rig::campaign::SlurmExecutor e(c);
    FAIL() << "an unwritable campaign folder was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not writable"), std::string::npos) << e.what();
  }
}

}  // namespace
