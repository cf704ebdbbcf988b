#include "step_pool.hpp"

#include <stdexcept>

namespace rig::sim::detail {
namespace {

// About 10–40 µs of polling (pause is 10–140 cycles) before a worker sleeps, or the
// caller waits, on a futex: longer spins cost the most when a core is shared.
constexpr int kSpins = 2000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

StepPool::StepPool(int threads) {
  if (threads < 2) throw std::invalid_argument("StepPool: needs at least 2 threads");
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int slot = 1; slot < threads; ++slot) workers_.emplace_back([this, slot] { work(slot); });
}

StepPool::~StepPool() {
  stop_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& t : workers_) t.join();
}

void StepPool::run_slot(int slot) noexcept {
  const std::size_t t = static_cast<std::size_t>(threads()), s = static_cast<std::size_t>(slot);
  const std::size_t b = n_ * s / t, e = n_ * (s + 1) / t;
  if (b >= e) return;
  try {
    fn_(ctx_, slot, b, e);
  } catch (...) {
    std::lock_guard lock(error_mu_);
    if (!error_) error_ = std::current_exception();
  }
}

void StepPool::work(int slot) {
  std::uint32_t seen = 0;
  for (;;) {
    std::uint32_t g = generation_.load(std::memory_order_acquire);
    for (int spin = 0; g == seen; ++spin) {
      if (spin < kSpins) cpu_relax();
      else generation_.wait(seen, std::memory_order_acquire);
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_) return;
    run_slot(slot);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void StepPool::run(std::size_t n, RangeFn fn, void* ctx) {
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  run_slot(0);
  int left = pending_.load(std::memory_order_acquire);
  for (int spin = 0; left != 0; ++spin) {
    if (spin < kSpins) cpu_relax();
    else pending_.wait(left, std::memory_order_acquire);
    left = pending_.load(std::memory_order_acquire);
  }
  if (error_) {
    std::exception_ptr e;
    std::swap(e, error_);
    std::rethrow_exception(e);
  }
}

}  // namespace rig::sim::detail
