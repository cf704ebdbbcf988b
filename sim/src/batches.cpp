// The batches of twin runs (rig/sim/twin.hpp): seeds side by side on threads, each run
// with the threads left over (threads_per_run), results in seed order whatever the count.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rig/sim/twin.hpp"

namespace rig::sim {

namespace {
int resolved_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}
}  // namespace

int threads_per_run(std::size_t runs, int threads) {
  const int t = resolved_threads(threads);
  const int side_by_side = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(t), std::max<std::size_t>(runs, 1)));
  return std::max(1, t / side_by_side);
}

namespace {
// Runs job(k) for k in [0, n) on `threads` threads (at most n); each job writes only its own
// slot, so the results do not depend on the thread count. The first exception is rethrown.
template <class F> void parallel_for(std::size_t n, int threads, F&& job) {
  threads = resolved_threads(threads);
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(n, 1)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mu;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= n) return;
      try {
        job(k);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

ProgressFn locked(ProgressFn p, std::mutex& mu) {
  if (!p) return {};
  return [p, &mu](const Progress& pr) {
    std::lock_guard lock(mu);
    p(pr);
  };
}
}  // namespace

std::vector<TwinRun> run_seeds(const TwinParams& params, const common::TestMethod& method,
                               const common::Specimen& specimen, std::span<const std::uint64_t> seeds,
                               int threads, ProgressFn progress) {
  std::vector<TwinRun> out(seeds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  const int each = threads_per_run(seeds.size(), threads);
  parallel_for(seeds.size(), threads, [&](std::size_t k) { out[k] = run_twin(params, method, specimen, seeds[k], pr, each); });
  return out;
}

std::vector<Bed> settle_beds(const TwinParams& params, const common::Specimen& specimen,
                             std::span<const std::uint64_t> seeds, int threads, ProgressFn progress) {
  std::vector<Bed> out(seeds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  const int each = threads_per_run(seeds.size(), threads);
  parallel_for(seeds.size(), threads, [&](std::size_t k) { out[k] = settle_bed(params, specimen, seeds[k], pr, each); });
  return out;
}

std::vector<TwinRun> run_on_beds(std::span<const Bed> beds, const TwinParams& params,
                                 const common::TestMethod& method, int threads, ProgressFn progress) {
  std::vector<TwinRun> out(beds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  const int each = threads_per_run(beds.size(), threads);
  parallel_for(beds.size(), threads, [&](std::size_t k) { out[k] = run_on_bed(beds[k], params, method, pr, each); });
  return out;
}

BedRuns try_run_on_beds(std::span<const Bed> beds, const TwinParams& params, const common::TestMethod& method,
                        int threads, ProgressFn progress) {
  std::vector<std::optional<TwinRun>> done(beds.size());
  std::vector<std::string> why(beds.size());
  std::mutex mu;
  auto pr = locked(progress, mu);
  const int each = threads_per_run(beds.size(), threads);
  parallel_for(beds.size(), threads, [&](std::size_t k) {
    try {
      done[k] = run_on_bed(beds[k], params, method, pr, each);
    } catch (const std::invalid_argument&) {
      throw;  // a parameter or method the twin refuses: every seed would fail the same way
    } catch (const std::exception& e) {
      why[k] = e.what();
    }
  });
  BedRuns out;
  for (std::size_t k = 0; k < beds.size(); ++k) {
    if (done[k]) out.runs.push_back(std::move(*done[k]));
    else out.failed.push_back({beds[k].seed, why[k]});
  }
  return out;
}

}  // namespace rig::sim
