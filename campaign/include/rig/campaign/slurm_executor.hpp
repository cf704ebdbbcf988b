#pragma once
// Rounds of tasks on a Slurm cluster: the task files go to the campaign folder on a shared
// path, one `sbatch --array` per round runs `rig sim task` on each, squeue is followed at
// poll_interval_s (>= 1 s) until every task has a result file; an element that left the
// queue without one (it failed, timed out, was cancelled, its node died) is submitted again
// up to `retries` times. Only this process (the head node) reads the results and writes the
// database.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rig/campaign/executor.hpp"
#include "rig/campaign/manifest.hpp"

namespace rig::campaign {

struct SlurmConfig {
  std::string campaign_root;            // shared folder: one sub-folder per campaign
  std::string campaign_id;              // empty: c-<UTC time>-<pid>; an existing one resumes it
  std::string partition, account;       // sbatch --partition, --account (empty: the cluster's default)
  int time_limit_min = 60;              // sbatch --time per run
  std::size_t max_array_size = 1000;    // elements per sbatch (the cluster's MaxArraySize - 1 at most)
  std::vector<std::string> sbatch_options;  // passed to sbatch as given, e.g. "--qos=short"
  int retries = 2;                      // resubmissions of an element that ended without a result
  std::string rig_binary;               // the worker on the compute nodes (empty: this executable)
  double poll_interval_s = 1.0;
  std::vector<std::string> command;     // recorded for `rig campaign resume` (empty: /proc/self/cmdline)
  std::function<bool()> interrupted;    // polled while waiting: true cancels what was submitted
};

// Scheduler figures of the tasks this executor ran (benchmarks): submit -> worker start,
// worker end -> result merged on the head node.
struct TaskTiming {
  double queue_s = 0, run_s = 0, merge_s = 0;
};

class SlurmExecutor final : public Executor {
 public:
  // Creates (or reopens) the campaign folder; throws std::runtime_error before anything is
  // submitted when it cannot be written. Before its first sbatch, run() also throws when a
  // probe job cannot see the folder from a compute node (check_shared).
  explicit SlurmExecutor(SlurmConfig config);
  std::vector<TaskResult> run(std::span<const Task> tasks) override;
  void cancel();                           // scancel of every job of the campaign
  void finish(const std::string& state);   // the manifest's final state ("done", "failed")
  const std::string& folder() const { return folder_; }
  const std::string& id() const { return manifest_.id; }
  const std::vector<TaskTiming>& timings() const { return timings_; }

 private:
  struct Element {             // one array element being followed
    std::size_t task = 0;      // index into the round's tasks
    std::string hash;
    std::string job;           // Slurm job id
    int array_index = 0;
    int attempts = 0;
    double submitted_unix_s = 0;
  };
  std::vector<Element> submit(std::vector<Element> elements);
  std::vector<std::string> placement_options() const;  // partition, account, sbatch_options
  void check_shared();                                   // the probe job, before the first sbatch
  std::vector<Element> adopt_running(const std::vector<std::string>& hashes);
  bool wait_interval(const std::function<bool()>& ready);
  std::optional<TaskResult> retry_or_give_up(Element& e, const Task& task, std::vector<Element>& again);
  std::string result_path(const std::string& hash) const;

  SlurmConfig config_;
  std::string folder_;
  Manifest manifest_;
  std::size_t rounds_ = 0;
  bool shared_checked_ = false;
  std::vector<TaskTiming> timings_;
};

}  // namespace rig::campaign
