#include "step_pool.hpp"

#include <algorithm>
#include <stdexcept>

namespace rig::sim::detail {
namespace {

// About 10–40 µs of polling (pause is 10–140 cycles) before a worker sleeps, or the
// caller waits, on a futex: longer spins cost the most when a core is shared.
constexpr int kSpins = 2000;
// Chunks per thread: enough that the caller can take over a worker's block when it is not
// running, few enough that a claim (one compare-exchange) stays negligible.
constexpr std::size_t kChunksPerThread = 8;
constexpr std::size_t kMaxChunks = 0xffff;  // 16 bits of claim_

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

constexpr std::uint64_t pack(std::uint32_t generation, std::size_t end, std::size_t next) {
  return (std::uint64_t{generation} << 32) | (std::uint64_t{end} << 16) | std::uint64_t{next};
}

}  // namespace

StepPool::StepPool(int threads) {
  if (threads < 2) throw std::invalid_argument("StepPool: needs at least 2 threads");
  blocks_ = std::make_unique<Block[]>(static_cast<std::size_t>(threads));
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work(static_cast<std::size_t>(k)); });
}

StepPool::~StepPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
}

std::size_t StepPool::chunks(std::size_t n) const {
  return std::min({n, kChunksPerThread * static_cast<std::size_t>(threads()), kMaxChunks});
}

bool StepPool::claim(std::uint32_t generation, std::size_t self, std::size_t& chunk) {
  const std::size_t t = static_cast<std::size_t>(threads());
  for (std::size_t k = 0; k < t; ++k) {
    auto& slot = blocks_[(self + k) % t].claim;
    std::uint64_t cur = slot.load(std::memory_order_acquire);
    for (;;) {
      const std::size_t end = (cur >> 16) & 0xffff, next = cur & 0xffff;
      if (static_cast<std::uint32_t>(cur >> 32) != generation || next >= end) break;
      if (slot.compare_exchange_weak(cur, cur + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        chunk = next;
        return true;
      }
    }
  }
  return false;
}

void StepPool::run_chunk(std::size_t chunk) noexcept {
  // Read before done_ counts this chunk: after that the caller may set up its next call.
  const std::size_t total = chunks_;
  const std::size_t b = n_ * chunk / total, e = n_ * (chunk + 1) / total;
  try {
    if (b < e) fn_(ctx_, chunk, b, e);
  } catch (...) {
    std::lock_guard lock(error_mu_);
    if (!error_) error_ = std::current_exception();
  }
  if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == total) done_.notify_one();
}

void StepPool::work(std::size_t self) {
  std::uint32_t seen = 0;
  for (;;) {
    std::uint32_t g = generation_.load(std::memory_order_acquire);
    for (int spin = 0; g == seen; ++spin) {
      if (spin < kSpins) cpu_relax();
      else generation_.wait(seen, std::memory_order_acquire);
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_.load(std::memory_order_acquire)) return;
    std::size_t chunk = 0;
    while (claim(g, self, chunk)) run_chunk(chunk);
  }
}

void StepPool::run(std::size_t n, ChunkFn fn, void* ctx) {
  const std::size_t chunks = this->chunks(n);
  if (chunks == 0) return;
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  chunks_ = chunks;
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t g = generation_.load(std::memory_order_relaxed) + 1;
  const std::size_t t = static_cast<std::size_t>(threads());
  for (std::size_t k = 0; k < t; ++k)
    blocks_[k].claim.store(pack(g, chunks * (k + 1) / t, chunks * k / t), std::memory_order_release);
  generation_.store(g, std::memory_order_release);
  generation_.notify_all();
  std::size_t chunk = 0;
  while (claim(g, 0, chunk)) run_chunk(chunk);
  std::uint32_t done = done_.load(std::memory_order_acquire);
  for (int spin = 0; done != chunks; ++spin) {
    if (spin < kSpins) cpu_relax();
    else done_.wait(done, std::memory_order_acquire);
    done = done_.load(std::memory_order_acquire);
  }
  if (error_) {
    std::exception_ptr e;
    std::swap(e, error_);
    std::rethrow_exception(e);
  }
}

}  // namespace rig::sim::detail
