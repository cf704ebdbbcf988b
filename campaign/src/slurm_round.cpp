// SlurmExecutor::run: one round of tasks through the queue (slurm_executor.hpp).
#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <spdlog/spdlog.h>
#include <stdexcept>

#include "rig/campaign/atomic_file.hpp"
#include "rig/campaign/process.hpp"
#include "rig/campaign/slurm_executor.hpp"

namespace rig::campaign {
namespace fs = std::filesystem;

// An element that left the queue without a result goes to `again` while it has retries
// left; after that it is a failed run naming its last log.
std::optional<TaskResult> SlurmExecutor::retry_or_give_up(Element& e, const Task& task, std::vector<Element>& again) {
  const std::string log = folder_ + "/logs/" + e.job + "_" + std::to_string(e.array_index) + ".out";
  if (e.attempts <= config_.retries) {
    spdlog::warn("campaign {}: task {} ({}) ended without a result (attempt {}, log {}): submitting it again",
                 manifest_.id, e.hash, task.label, e.attempts, log);
    again.push_back(std::move(e));
    return std::nullopt;
  }
  TaskResult r;
  r.task_hash = e.hash;
  r.error = "slurm: task " + e.hash + " ended without a result " + std::to_string(e.attempts) +
            " times (last log: " + log + ")";
  return r;
}

// Tasks with a result file already (a resumed campaign) are read, not run; the others are
// followed until their result appears or they leave the queue without one (retried).
std::vector<TaskResult> SlurmExecutor::run(std::span<const Task> tasks) {
  std::vector<std::optional<TaskResult>> results(tasks.size());
  std::vector<std::string> hashes(tasks.size());
  std::vector<Element> missing;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    hashes[k] = task_hash(tasks[k]);
    const std::string task_file = folder_ + "/tasks/" + hashes[k] + ".json";
    if (!fs::exists(task_file)) write_file_atomic(task_file, task_json(tasks[k]));
    const std::string out = result_path(hashes[k]);
    if (fs::exists(out)) results[k] = result_from_json(read_file(out), out, hashes[k]);
  }
  std::vector<Element> running = adopt_running(hashes);
  std::set<std::size_t> followed;
  for (const auto& e : running) followed.insert(e.task);
  for (std::size_t k = 0; k < tasks.size(); ++k)
    if (!results[k] && !followed.count(k)) missing.push_back({k, hashes[k], "", 0, 0, 0});
  for (auto& e : submit(std::move(missing))) running.push_back(std::move(e));

  // squeue at most once per poll interval; result files every 100 ms in between.
  auto last_squeue = std::chrono::steady_clock::now();
  auto any_result = [&] {
    for (const auto& e : running)
      if (fs::exists(result_path(e.hash))) return true;
    return false;
  };
  while (!running.empty()) {
    if (!wait_interval(any_result))
      throw std::runtime_error("interrupted: campaign " + manifest_.id + " cancelled (scancel)");
    const bool ask = std::chrono::steady_clock::now() - last_squeue >=
                     std::chrono::duration<double>(config_.poll_interval_s);
    std::optional<std::set<std::string>> live;
    if (ask) {
      std::set<std::string> jobs;
      for (const auto& e : running) jobs.insert(e.job);
      live = squeue_live(jobs);
      last_squeue = std::chrono::steady_clock::now();
    }
    std::vector<Element> still, again;
    for (auto& e : running) {
      const std::string out = result_path(e.hash);
      // Without a fresh squeue answer (not asked, or it failed) an element is still alive.
      const bool alive = !live || live->count(e.job + "_" + std::to_string(e.array_index)) > 0;
      if (!fs::exists(out)) {
        if (alive) {
          still.push_back(std::move(e));
          continue;
        }
        if (!fs::exists(out)) {  // left the queue without a result: failed, timed out, cancelled
          if (auto given_up = retry_or_give_up(e, tasks[e.task], again)) results[e.task] = std::move(*given_up);
          continue;
        }
      }
      results[e.task] = result_from_json(read_file(out), out, e.hash);
      const double merged = unix_now_s();
      timings_.push_back({results[e.task]->started_unix_s - e.submitted_unix_s,
                          results[e.task]->finished_unix_s - results[e.task]->started_unix_s,
                          merged - results[e.task]->finished_unix_s});
    }
    for (auto& e : submit(std::move(again))) still.push_back(std::move(e));
    running = std::move(still);
  }
  std::vector<TaskResult> out;
  for (auto& r : results) out.push_back(std::move(*r));
  return out;
}

}  // namespace rig::campaign
