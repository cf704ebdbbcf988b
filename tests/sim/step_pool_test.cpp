// The fork-join pool of one simulation's loops (sim/src/step_pool.hpp): every index once,
// ranges by index alone, exceptions carried to the caller, and the batch split of threads
// between runs (threads_per_run).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "rig/sim/simulation.hpp"
#include "small_bed.hpp"
#include "rig/sim/twin.hpp"
#include "step_pool.hpp"

namespace rig::sim {
namespace {

TEST(StepPool, EveryIndexRunsExactlyOnce) {
  for (int threads : {2, 3, 5}) {
    detail::StepPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u, 100000u}) {
      std::vector<std::atomic<int>> hits(n);
      std::atomic<std::size_t> calls{0};
      auto f = [&](std::size_t b, std::size_t e) {
        ++calls;
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      };
      for (int round = 0; round < 50; ++round) pool.for_ranges(n, f);  // reused call after call
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 50) << "n " << n << " index " << i;
      EXPECT_EQ(calls.load(), 50 * pool.chunks(n));  // an empty chunk is never made
    }
  }
}

TEST(StepPool, TheChunksDependOnTheIndexOnly) {
  for (int threads : {2, 3}) {
    detail::StepPool pool(threads);
    for (std::size_t n : {5u, 10u, 2022u}) {
      const std::size_t k = pool.chunks(n);
      EXPECT_EQ(k, std::min<std::size_t>(n, 8u * static_cast<std::size_t>(threads)));
      std::vector<std::pair<std::size_t, std::size_t>> seen(k);
      auto f = [&](std::size_t c, std::size_t b, std::size_t e) { seen[c] = {b, e}; };
      pool.for_slots(n, f);
      for (std::size_t c = 0; c < k; ++c)
        EXPECT_EQ(seen[c], (std::pair<std::size_t, std::size_t>{n * c / k, n * (c + 1) / k})) << n << " " << c;
    }
  }
}

// A worker that stops (descheduled on a shared machine; here it sleeps in its first chunk)
// holds the call up only for the chunk it has started: the caller runs all the others. With
// one range per thread the worker's whole half would have waited for it.
TEST(StepPool, AStalledWorkerHoldsUpOnlyTheChunkItStarted) {
  detail::StepPool pool(2);
  const std::size_t n = 64, chunk = n / pool.chunks(n);
  const auto caller = std::this_thread::get_id();
  std::atomic<std::size_t> hits{0}, by_caller{0};
  std::atomic<bool> stalled{false};
  auto f = [&](std::size_t b, std::size_t e) {
    if (std::this_thread::get_id() != caller && !stalled.exchange(true))
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(5 * (e - b));  // some work
    while (std::chrono::steady_clock::now() < until) {
    }
    hits += e - b;
    if (std::this_thread::get_id() == caller) by_caller += e - b;
  };
  // Until a worker has taken a chunk (the first calls may end before it wakes).
  for (int round = 0; round < 20000 && !stalled; ++round) {
    hits = 0;
    by_caller = 0;
    pool.for_ranges(n, f);
    EXPECT_EQ(hits.load(), n);
  }
  ASSERT_TRUE(stalled) << "the worker never took a chunk";
  EXPECT_GE(by_caller.load(), n - chunk);
}

TEST(StepPool, AWorkersExceptionReachesTheCallerAndThePoolGoesOn) {
  detail::StepPool pool(2);
  auto bad = [](std::size_t b, std::size_t) {
    if (b > 0) throw std::runtime_error("range at " + std::to_string(b));
  };
  EXPECT_THROW(pool.for_ranges(10, bad), std::runtime_error);
  std::atomic<int> sum{0};
  auto good = [&](std::size_t b, std::size_t e) { sum += static_cast<int>(e - b); };
  pool.for_ranges(10, good);
  EXPECT_EQ(sum.load(), 10);
}

TEST(StepPool, OneThreadIsRefused) { EXPECT_THROW(detail::StepPool(1), std::invalid_argument); }

TEST(StepPool, ABatchGivesLeftOverThreadsToEachRun) {
  EXPECT_EQ(threads_per_run(1, 2), 2);  // one interactive replay: the whole machine
  EXPECT_EQ(threads_per_run(4, 2), 1);  // four seeds on two threads: two runs at a time
  EXPECT_EQ(threads_per_run(2, 8), 4);
  EXPECT_EQ(threads_per_run(3, 8), 2);  // 3 side by side, 2 each: 6 of 8
  EXPECT_EQ(threads_per_run(0, 2), 2);
  EXPECT_GE(threads_per_run(1, 0), 1);  // 0: the machine's cores
}

TEST(SimulationThreads, AreUsedFromTheRulesParticlesAThread) {
  Simulation s(SimConfig{});
  EXPECT_EQ(s.threads(), 1);
  const int below = 2 * static_cast<int>(Simulation::kMinParticlesPerThread) - 1;
  for (int k = 0; k < below; ++k) s.add_particle(0.01 * (k % 40), 0.01 * ((k / 40) % 40), 0.01 * (k / 1600), 0.004);
  s.set_threads(2);
  EXPECT_EQ(s.threads(), 1);  // one particle short of the rule's count for 2 threads
  s.add_particle(0.5, 0.5, 0.5, 0.004);
  EXPECT_EQ(s.threads(), 2);
  s.set_threads(3);
  EXPECT_EQ(s.threads(), 1);
  s.set_threads(3, 0);  // a caller's own rule (the tests: threads on small beds)
  EXPECT_EQ(s.threads(), 3);
  s.set_threads(1);
  EXPECT_EQ(s.threads(), 1);
  EXPECT_THROW(s.set_threads(0), std::invalid_argument);
}

TEST(SimulationThreads, TheRunSaysHowManyItUsed) {
  auto p = testing::small_params();
  p.replay.extraction_speedup = 20;
  p.replay.allow_unvalidated_speedup = true;
  const Bed bed = settle_bed(p, testing::small_specimen(), 7);
  const auto threads_of = [](const TwinRun& r) { return nlohmann::json::parse(r.metadata_json).at("threads").get<int>(); };
  EXPECT_EQ(threads_of(run_on_bed(bed, p, testing::small_method(2.0), {}, 2)), 1) << bed.particle_count << " particles";
  EXPECT_EQ(threads_of(run_on_bed(bed, p, testing::small_method(2.0), {}, 2, 0)), 2);
}

}  // namespace
}  // namespace rig::sim
