// The campaign's bookkeeping without a cluster: the manifest, the folder's status, and the
// Slurm executor's rounds (array jobs, the split by max_array_size, retries of an element
// that leaves the queue without a result, a resumed campaign) against a fake sbatch, squeue
// and scancel on PATH. The fake records every call and plays the queue from a state folder;
// its workers copy results staged by the test. The real scheduler is tested by
// campaign_slurm_test.sh (label slurm), on a local cluster.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rig/campaign/atomic_file.hpp"
#include "rig/campaign/manifest.hpp"
#include "rig/campaign/slurm_executor.hpp"
#include "rig/campaign/task.hpp"
#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rig::campaign;

// sbatch: `--wait --wrap=CMD` (the shared-folder probe) runs CMD, or fails when the mode is
// "unshared"; an array job prints the next job id and then, by mode, runs its elements now
// ("run": job.sh with SLURM_ARRAY_TASK_ID), leaves them queued ("pending": squeue lists
// them) or lets them vanish ("vanish": no result, not queued).
const char* const kSbatch = R"SH(#!/bin/sh
s=$FAKE_SLURM_STATE
id=$(cat "$s/next_id" 2>/dev/null || echo 100); echo $((id + 1)) > "$s/next_id"
echo "$*" >> "$s/sbatch.log"
mode=$(cat "$s/mode" 2>/dev/null || echo run)
wrap=; array=; script=; list=
for a in "$@"; do
  case "$a" in
    --wrap=*) wrap=${a#--wrap=} ;;
    --array=*) array=${a#--array=} ;;
    -*) ;;
    *) if [ -z "$script" ]; then script=$a; else list=$a; fi ;;
  esac
done
echo "$id"
if [ -n "$wrap" ]; then
  [ "$mode" = unshared ] && exit 1
  sh -c "$wrap"; exit $?
fi
last=${array#0-}; i=0
while [ "$i" -le "$last" ]; do
  case "$mode" in
    run) SLURM_ARRAY_TASK_ID=$i sh "$script" "$list" >/dev/null 2>&1 || true ;;
    pending) echo "${id}_$i" >> "$s/live" ;;
  esac
  i=$((i + 1))
done
)SH";
// squeue -o %i lists the live elements; -o %T their states (all PENDING here).
const char* const kSqueue = R"SH(#!/bin/sh
echo "$*" >> "$FAKE_SLURM_STATE/squeue.log"
[ -f "$FAKE_SLURM_STATE/live" ] || exit 0
case "$*" in
  *%T*) sed 's/.*/PENDING/' "$FAKE_SLURM_STATE/live" ;;
  *) cat "$FAKE_SLURM_STATE/live" ;;
esac
)SH";
const char* const kScancel = R"SH(#!/bin/sh
echo "$*" >> "$FAKE_SLURM_STATE/scancel.log"
: > "$FAKE_SLURM_STATE/live"
exit "${FAKE_SCANCEL_EXIT:-0}"
)SH";
// The worker: `rig sim task IN OUT` copies the result the test staged for OUT's name.
const char* const kRig = R"SH(#!/bin/sh
staged="$FAKE_SLURM_STATE/staged/$(basename "$4")"
[ -f "$staged" ] || exit 1
cp "$staged" "$4"
)SH";

void write_script(const fs::path& p, const char* text) {
  std::ofstream(p) << text;
  fs::permissions(p, fs::perms::owner_all);
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream f(p);
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

// Tasks are never run here: what matters is their hash (their file's name).
Task task(std::uint64_t seed) {
  Task t;
  t.bed_params = rig::sim::TwinParams::named("cohesive");
  t.run_params = t.bed_params;
  t.specimen = rig::common::reference_specimen("loam", 20);
  t.method = rig::common::paper_method_at_speed(500);
  t.seed = seed;
  t.label = "loam 20 % seed " + std::to_string(seed);
  return t;
}

TaskResult result_for(const Task& t, double run_s) {
  TaskResult r;
  r.ok = true;
  r.task_hash = task_hash(t);
  r.build_id = "test";
  r.host = "fake";
  r.started_unix_s = 1000.0;
  r.finished_unix_s = 1000.0 + run_s;
  r.run.seed = t.seed;
  return r;
}

class FakeSlurm : public ::testing::Test {
 protected:
  fs::path root = fs::temp_directory_path() / ("rig-campaign-round-" + std::to_string(::getpid()));
  fs::path bin = root / "bin", state = root / "state", campaigns = root / "campaigns";
  std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";

  void SetUp() override {
    fs::remove_all(root);
    for (const auto& d : {bin, state, state / "staged", campaigns}) fs::create_directories(d);
    write_script(bin / "sbatch", kSbatch);
    write_script(bin / "squeue", kSqueue);
    write_script(bin / "scancel", kScancel);
    write_script(bin / "rig", kRig);
    setenv("PATH", (bin.string() + ":" + old_path).c_str(), 1);
    setenv("FAKE_SLURM_STATE", state.c_str(), 1);
    unsetenv("FAKE_SCANCEL_EXIT");
  }
  void TearDown() override {
    setenv("PATH", old_path.c_str(), 1);
    fs::remove_all(root);
  }
  void mode(const char* m) { std::ofstream(state / "mode") << m << "\n"; }
  void stage(const Task& t, double run_s = 2.0) {
    write_file_atomic((state / "staged" / (task_hash(t) + ".json")).string(), result_json(result_for(t, run_s)));
  }
  SlurmConfig config(const std::string& id) {
    SlurmConfig c;
    c.campaign_root = campaigns.string();
    c.campaign_id = id;
    c.rig_binary = (bin / "rig").string();
    c.command = {"calibrate", "--executor", "slurm"};
    c.retries = 2;
    return c;
  }
  // The array submissions sbatch saw (the probe job is the one with --wrap).
  std::vector<std::string> arrays() {
    std::vector<std::string> out;
    for (const auto& l : lines_of(state / "sbatch.log"))
      if (l.find("--array=") != std::string::npos) out.push_back(l.substr(l.find("--array="), l.find(' ', l.find("--array=")) - l.find("--array=")));
    return out;
  }
};

TEST_F(FakeSlurm, ARoundIsOneArrayJobWhoseListFileNamesTheTasksInOrder) {
  const std::vector<Task> tasks = {task(1), task(2), task(3)};
  for (const auto& t : tasks) stage(t);
  SlurmExecutor ex(config("c1"));
  const auto results = ex.run(tasks);
  ASSERT_EQ(results.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(results[k].ok) << results[k].error;
    EXPECT_EQ(results[k].task_hash, task_hash(tasks[k]));
    EXPECT_EQ(results[k].run.seed, tasks[k].seed);
  }
  EXPECT_EQ(arrays(), std::vector<std::string>{"--array=0-2"});
  EXPECT_EQ(lines_of(state / "sbatch.log").size(), 2u);  // the probe, then the round
  const Manifest m = read_manifest(ex.folder());
  ASSERT_EQ(m.jobs.size(), 1u);
  EXPECT_EQ(m.jobs[0].tasks, 3u);
  EXPECT_EQ(m.state, "running");
  EXPECT_EQ(m.command, (std::vector<std::string>{"calibrate", "--executor", "slurm"}));
  EXPECT_EQ(lines_of(m.jobs[0].list_file),
            (std::vector<std::string>{task_hash(tasks[0]), task_hash(tasks[1]), task_hash(tasks[2])}));
  ex.finish("done");
  EXPECT_EQ(read_manifest(ex.folder()).state, "done");
  EXPECT_EQ(ex.timings().size(), 3u);
}

TEST_F(FakeSlurm, MaxArraySizeSplitsARoundIntoSeveralJobs) {
  const std::vector<Task> tasks = {task(1), task(2), task(3), task(4), task(5)};
  for (const auto& t : tasks) stage(t);
  auto c = config("c2");
  c.max_array_size = 2;
  SlurmExecutor ex(c);
  const auto results = ex.run(tasks);
  for (const auto& r : results) EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(arrays(), (std::vector<std::string>{"--array=0-1", "--array=0-1", "--array=0-0"}));
  const Manifest m = read_manifest(ex.folder());
  ASSERT_EQ(m.jobs.size(), 3u);
  EXPECT_EQ(lines_of(m.jobs[2].list_file), std::vector<std::string>{task_hash(tasks[4])});
  EXPECT_NE(m.jobs[0].id, m.jobs[1].id);
}

TEST_F(FakeSlurm, AnElementThatLeavesWithoutAResultIsRetriedThenAFailedRun) {
  const std::vector<Task> tasks = {task(1), task(2)};
  stage(tasks[0]);  // task 2's worker finds nothing: it exits without a result
  SlurmExecutor ex(config("c3"));
  const auto results = ex.run(tasks);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(results[0].ok);
  EXPECT_FALSE(results[1].ok);
  EXPECT_EQ(results[1].task_hash, task_hash(tasks[1]));
  EXPECT_NE(results[1].error.find("ended without a result 3 times"), std::string::npos) << results[1].error;
  EXPECT_NE(results[1].error.find("/logs/"), std::string::npos) << results[1].error;
  // The round, then one resubmission per retry (config: 2), each of that element alone.
  EXPECT_EQ(arrays(), (std::vector<std::string>{"--array=0-1", "--array=0-0", "--array=0-0"}));
  const Manifest m = read_manifest(ex.folder());
  ASSERT_EQ(m.jobs.size(), 3u);
  EXPECT_EQ(lines_of(m.jobs[2].list_file), std::vector<std::string>{task_hash(tasks[1])});
}

TEST_F(FakeSlurm, AResumedCampaignReadsItsResultsAndSubmitsOnlyWhatIsMissing) {
  const std::vector<Task> tasks = {task(1), task(2), task(3)};
  {
    mode("vanish");  // the first attempt's elements die with nothing (a cancelled job, say)
    auto c = config("c4");
    c.retries = 0;
    SlurmExecutor first(c);
    const auto r = first.run(tasks);
    for (const auto& x : r) EXPECT_FALSE(x.ok);
  }
  // Two results arrived meanwhile (a late node), the third is still to run.
  const fs::path folder = campaigns / "c4";
  for (int k : {0, 1}) write_file_atomic((folder / "results" / (task_hash(tasks[k]) + ".json")).string(),
                                         result_json(result_for(tasks[k], 1.0)));
  mode("run");
  stage(tasks[2]);
  fs::remove(state / "sbatch.log");
  SlurmExecutor again(config("c4"));
  const auto results = again.run(tasks);
  for (const auto& r : results) EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(arrays(), std::vector<std::string>{"--array=0-0"});
  const Manifest m = read_manifest(folder);
  ASSERT_EQ(m.jobs.size(), 2u);  // the first attempt's job and this one, rounds numbered on
  EXPECT_EQ(fs::path(m.jobs[1].list_file).filename(), "round-2.txt");
  EXPECT_EQ(lines_of(m.jobs[1].list_file), std::vector<std::string>{task_hash(tasks[2])});
}

TEST_F(FakeSlurm, AResumedCampaignFollowsItsQueuedElementsInsteadOfSubmittingThem) {
  const std::vector<Task> tasks = {task(7)};
  const fs::path folder = campaigns / "c5";
  fs::create_directories(folder / "rounds");
  write_file_atomic((folder / "rounds" / "round-1.txt").string(), task_hash(tasks[0]) + "\n");
  Manifest m;
  m.id = "c5";
  m.command = {"calibrate"};
  m.created_unix_s = unix_now_s();
  m.jobs.push_back({"77", (folder / "rounds" / "round-1.txt").string(), 1, unix_now_s()});
  write_manifest(folder.string(), m);
  std::ofstream(state / "live") << "77_0\n";
  // The queued element finishes a little later.
  std::thread node([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    write_file_atomic((folder / "results" / (task_hash(tasks[0]) + ".json")).string(),
                      result_json(result_for(tasks[0], 1.0)));
  });
  SlurmExecutor ex(config("c5"));
  const auto results = ex.run(tasks);
  node.join();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].ok);
  EXPECT_FALSE(fs::exists(state / "sbatch.log")) << "a queued element was submitted again";
}

TEST_F(FakeSlurm, AFolderTheNodesCannotSeeIsRefusedBeforeAnyTaskIsSubmitted) {
  mode("unshared");
  SlurmExecutor ex(config("c6"));
  try {
    ex.run(std::vector<Task>{task(1)});
    FAIL() << "an unshared folder was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not visible from the compute nodes"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(arrays().empty());
  EXPECT_TRUE(read_manifest(ex.folder()).jobs.empty());
}

TEST_F(FakeSlurm, InterruptingAWaitCancelsEveryJobOfTheCampaign) {
  mode("pending");
  auto c = config("c7");
  const auto t0 = std::chrono::steady_clock::now();
  c.interrupted = [t0] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(500); };
  SlurmExecutor ex(c);
  EXPECT_THROW(ex.run(std::vector<Task>{task(1), task(2)}), std::runtime_error);
  const auto cancelled = lines_of(state / "scancel.log");
  ASSERT_EQ(cancelled.size(), 1u);
  EXPECT_EQ(cancelled[0], read_manifest(ex.folder()).jobs.at(0).id);
  EXPECT_EQ(read_manifest(ex.folder()).state, "cancelled");
}

TEST_F(FakeSlurm, ManifestRoundTripsAndAMalformedOneIsRefusedNamingItsFile) {
  const fs::path folder = campaigns / "m1";
  fs::create_directories(folder);
  Manifest m;
  m.id = "m1";
  m.state = "done";
  m.command = {"validate", "--seeds", "4"};
  m.cwd = "/lab";
  m.created_unix_s = 1234.5;
  m.jobs.push_back({"42", "rounds/round-1.txt", 12, 1240.0});
  write_manifest(folder.string(), m);
  const Manifest back = read_manifest(folder.string());
  EXPECT_EQ(back.id, "m1");
  EXPECT_EQ(back.state, "done");
  EXPECT_EQ(back.command, m.command);
  EXPECT_EQ(back.cwd, "/lab");
  EXPECT_EQ(back.created_unix_s, 1234.5);
  EXPECT_GT(back.updated_unix_s, 1.7e9);  // set when written
  ASSERT_EQ(back.jobs.size(), 1u);
  EXPECT_EQ(back.jobs[0].id, "42");
  EXPECT_EQ(back.jobs[0].tasks, 12u);

  std::ofstream(manifest_path(folder.string())) << "{\"id\": \"m1\", \"state\": ";
  try {
    read_manifest(folder.string());
    FAIL() << "a truncated manifest was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(manifest_path(folder.string())), std::string::npos) << e.what();
  }
}

TEST_F(FakeSlurm, CampaignsAreListedOldestFirst) {
  for (const auto& [id, created] : {std::pair{"zz-old", 100.0}, std::pair{"aa-new", 200.0}}) {
    fs::create_directories(campaigns / id);
    Manifest m;
    m.id = id;
    m.created_unix_s = created;
    write_manifest((campaigns / id).string(), m);
  }
  fs::create_directories(campaigns / "not-a-campaign");
  EXPECT_EQ(campaign_ids(campaigns.string()), (std::vector<std::string>{"zz-old", "aa-new"}));
}

TEST_F(FakeSlurm, StatusCountsTheFolderAndTheQueue) {
  const fs::path folder = campaigns / "s1";
  for (const char* sub : {"tasks", "results"}) fs::create_directories(folder / sub);
  const std::vector<Task> tasks = {task(1), task(2), task(3), task(4)};
  for (const auto& t : tasks) write_file_atomic((folder / "tasks" / (task_hash(t) + ".json")).string(), task_json(t));
  write_file_atomic((folder / "results" / (task_hash(tasks[0]) + ".json")).string(), result_json(result_for(tasks[0], 1800)));
  TaskResult failed = result_for(tasks[1], 0);
  failed.ok = false;
  failed.error = "a particle left the container";
  write_file_atomic((folder / "results" / (task_hash(tasks[1]) + ".json")).string(), result_json(failed));
  write_file_atomic((folder / "results" / (task_hash(tasks[2]) + ".json")).string(), "{\"format\": ");
  Manifest m;
  m.id = "s1";
  m.created_unix_s = unix_now_s() - 60;
  m.jobs.push_back({"90", "", 4, m.created_unix_s});
  write_manifest(folder.string(), m);
  std::ofstream(state / "live") << "90_2\n90_3\n";
  const CampaignStatus s = campaign_status(folder.string());
  EXPECT_EQ(s.tasks, 4u);
  EXPECT_EQ(s.done, 2u);
  EXPECT_EQ(s.failed_runs, 1u);
  EXPECT_EQ(s.bad_results, 1u);
  EXPECT_EQ(s.pending, 2u);
  EXPECT_DOUBLE_EQ(s.cpu_hours, 0.5);
  EXPECT_GE(s.wall_s, 59.0);
}

TEST_F(FakeSlurm, CancelNamesEveryJobAndAFailingScancelIsAnError) {
  const fs::path folder = campaigns / "x1";
  fs::create_directories(folder);
  Manifest m;
  m.id = "x1";
  m.jobs = {{"11", "", 1, 0}, {"12", "", 1, 0}};
  write_manifest(folder.string(), m);
  cancel_campaign(folder.string());
  EXPECT_EQ(lines_of(state / "scancel.log"), std::vector<std::string>{"11 12"});
  EXPECT_EQ(read_manifest(folder.string()).state, "cancelled");

  setenv("FAKE_SCANCEL_EXIT", "1", 1);
  m.state = "running";
  write_manifest(folder.string(), m);
  try {
    cancel_campaign(folder.string());
    FAIL() << "a failed scancel was taken for a cancel";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scancel failed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_manifest(folder.string()).state, "running");
}

}  // namespace
