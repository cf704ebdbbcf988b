// The fork-join pool of one simulation's loops (sim/src/step_pool.hpp): every index once,
// ranges by index alone, exceptions carried to the caller, and the batch split of threads
// between runs (threads_per_run).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "rig/sim/simulation.hpp"
#include "small_bed.hpp"
#include "rig/sim/twin.hpp"
#include "step_pool.hpp"

namespace rig::sim {
namespace {

TEST(StepPool, EveryIndexRunsExactlyOnceInContiguousRanges) {
  for (int threads : {2, 3, 5}) {
    detail::StepPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<std::atomic<int>> hits(n);
      std::atomic<int> calls{0};
      auto f = [&](std::size_t b, std::size_t e) {
        ++calls;
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      };
      for (int round = 0; round < 50; ++round) pool.for_ranges(n, f);  // reused call after call
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 50) << "n " << n << " index " << i;
      // An empty range is not called: at most one call per thread and round.
      EXPECT_LE(calls.load(), 50 * std::min<int>(threads, static_cast<int>(n)));
    }
  }
}

TEST(StepPool, TheRangesDependOnTheIndexOnly) {
  detail::StepPool pool(3);
  std::vector<std::pair<std::size_t, std::size_t>> seen(3);
  auto f = [&](std::size_t b, std::size_t e) { seen[b / 3] = {b, e}; };
  pool.for_ranges(10, f);
  EXPECT_EQ(seen[0], (std::pair<std::size_t, std::size_t>{0, 3}));
  EXPECT_EQ(seen[1], (std::pair<std::size_t, std::size_t>{3, 6}));
  EXPECT_EQ(seen[2], (std::pair<std::size_t, std::size_t>{6, 10}));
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

TEST(SimulationThreads, AreUsedFromAThousandParticlesAThread) {
  Simulation s(SimConfig{});
  EXPECT_EQ(s.threads(), 1);
  for (int k = 0; k < 1999; ++k) s.add_particle(0.01 * (k % 40), 0.01 * ((k / 40) % 40), 0.01 * (k / 1600), 0.004);
  s.set_threads(2);
  EXPECT_EQ(s.threads(), 1);  // 1,999 particles: below 1,000 a thread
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
