#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "rig/campaign/executor.hpp"

namespace rig::campaign {

std::vector<TaskResult> LocalExecutor::run(std::span<const Task> tasks) {
  std::vector<TaskResult> out(tasks.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t n = std::min<std::size_t>(tasks.size(), threads_ > 0 ? static_cast<unsigned>(threads_) : hw);
  std::atomic<std::size_t> next{0};
  std::exception_ptr first_error;
  std::mutex mu;
  auto work = [&] {
    for (std::size_t k; (k = next++) < tasks.size();) {
      try {
        out[k] = run_task(tasks[k]);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!first_error) first_error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < n; ++i) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return out;
}

sim::BedRuns bed_runs(std::span<const Task> tasks, std::vector<TaskResult> results) {
  sim::BedRuns out;
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (results[k].ok) out.runs.push_back(std::move(results[k].run));
    else out.failed.push_back({tasks[k].seed, results[k].error});
  }
  return out;
}

}  // namespace rig::campaign
