#pragma once
// One twin run as a self-contained task: everything it needs in one JSON file (the bed's
// parameters, the run's parameters, the specimen, the method, the seed), its result in
// another. The twin is deterministic per seed, so a task settles its own bed: the result
// depends only on the task file, wherever it runs (`rig sim task IN OUT` or in-process).
#include <cstdint>
#include <string>

#include "rig/common/method.hpp"
#include "rig/common/specimen.hpp"
#include "rig/sim/params.hpp"
#include "rig/sim/twin.hpp"

namespace rig::campaign {

struct Task {
  sim::TwinParams bed_params;  // what the bed is settled with (the texture's base set)
  sim::TwinParams run_params;  // what the replay runs with (calibrated contacts applied)
  common::Specimen specimen;
  common::TestMethod method;
  std::uint64_t seed = 1;
  std::string label;           // for people: "loam 15 % seed 2"
};

struct TaskResult {
  bool ok = false;
  std::string error;           // the twin's std::runtime_error when !ok (a failed run)
  sim::TwinRun run;            // when ok; run.bed has figures but no state
  std::string task_hash;       // task_hash() of the task it answers
  std::string build_id;        // the build that ran it
  std::string host;
  double started_unix_s = 0, finished_unix_s = 0;  // wall clock of the worker
};

std::string task_json(const Task& t);
// Throws std::runtime_error naming `where` (a file) when the text is not a task.
Task task_from_json(const std::string& text, const std::string& where);
// 16 hex digits of FNV-1a over task_json(t): the task's name in a campaign folder, so the
// same run asked again (a resumed campaign) finds its result.
std::string task_hash(const Task& t);

std::string result_json(const TaskResult& r);
// Throws std::runtime_error naming `where` for malformed or partial JSON, a missing field,
// or (when expected_hash is not empty) a result of another task.
TaskResult result_from_json(const std::string& text, const std::string& where,
                            const std::string& expected_hash = {});

// settle_bed(bed_params) + run_on_bed(run_params). A failed replay (std::runtime_error: a
// particle left the container) is a result with ok = false; std::invalid_argument propagates.
TaskResult run_task(const Task& t);

// `rig sim task IN OUT`: reads IN, runs it, writes OUT atomically (atomic_file.hpp).
void run_task_file(const std::string& in_path, const std::string& out_path);

}  // namespace rig::campaign
