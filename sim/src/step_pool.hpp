#pragma once
// A fork-join pool for the loops of one simulation step. `for_ranges(n, f)` cuts [0, n)
// into one contiguous range per thread, by index alone, runs f(begin, end) on each (the
// calling thread takes the first) and returns when all are done. Nothing depends on which
// thread runs a range or when, so a loop whose iterations write only their own slots gives
// the same bits at any thread count (Simulation::set_threads relies on that).
//
// A step of a twin bed lasts 20–200 µs, so the workers spin for a few microseconds between
// calls before they sleep on a futex (std::atomic::wait): a sleeping worker would cost a
// wake-up per call, a spinning one a core that is not needed elsewhere.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rig::sim::detail {

class StepPool {
 public:
  // `threads` >= 2: the caller and threads − 1 workers.
  explicit StepPool(int threads);
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // f(begin, end) on every range; the first exception thrown by a range is rethrown here
  // once all ranges have ended.
  template <class F> void for_ranges(std::size_t n, F& f) {
    run(n, [](void* ctx, int, std::size_t b, std::size_t e) { (*static_cast<F*>(ctx))(b, e); }, &f);
  }
  // f(slot, begin, end), slot in [0, threads()): the range's place in index order, for
  // per-range outputs that are joined in slot order afterwards.
  template <class F> void for_slots(std::size_t n, F& f) {
    run(n, [](void* ctx, int slot, std::size_t b, std::size_t e) { (*static_cast<F*>(ctx))(slot, b, e); }, &f);
  }

 private:
  using RangeFn = void (*)(void*, int, std::size_t, std::size_t);
  void run(std::size_t n, RangeFn fn, void* ctx);
  void work(int slot);
  void run_slot(int slot) noexcept;

  std::vector<std::thread> workers_;
  RangeFn fn_ = nullptr;  // the call's job, published by generation_
  void* ctx_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<std::uint32_t> generation_{0};  // one per call; workers wait for it to change
  std::atomic<int> pending_{0};               // workers not yet done with the call
  bool stop_ = false;                         // published by generation_ too
  std::mutex error_mu_;
  std::exception_ptr error_;
};

}  // namespace rig::sim::detail
