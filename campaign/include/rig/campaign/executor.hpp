#pragma once
// Where a round of tasks runs. The calibration hands one round (one evaluation: every seed
// of a condition) to an Executor and waits for all its results, as it waits for its threads
// without one (calibration/src/twin_setup.cpp, run_condition).
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "rig/campaign/task.hpp"
#include "rig/sim/twin.hpp"

namespace rig::campaign {

class Executor {
 public:
  virtual ~Executor() = default;
  // One result per task, in task order. A task that could not be run at all (a worker that
  // crashed or timed out more often than allowed) is a result with ok = false.
  virtual std::vector<TaskResult> run(std::span<const Task> tasks) = 0;
};

// Tasks on this machine's threads (<= 0: all cores), each settling its own bed.
class LocalExecutor final : public Executor {
 public:
  explicit LocalExecutor(int threads = 0) : threads_(threads) {}
  std::vector<TaskResult> run(std::span<const Task> tasks) override;

 private:
  int threads_;
};

// Results as the twin's BedRuns (completed runs and failed ones, in task order).
sim::BedRuns bed_runs(std::span<const Task> tasks, std::vector<TaskResult> results);

}  // namespace rig::campaign
