#pragma once
// A fork-join pool for the loops of one simulation step. `for_ranges(n, f)` cuts [0, n)
// into chunks by index alone (chunks(n) of them), runs f(begin, end) on each and returns
// when all are done. The caller works too: it takes chunks until none is left, and the
// workers take what they can meanwhile. Nothing depends on which thread runs a chunk or when,
// so a loop whose iterations write only their own slots gives the same bits at any thread
// count (Simulation::set_threads relies on that).
//
// Each thread owns a block of chunks, the same block call after call, and takes its own
// first: its particles stay in its core's cache (chunks handed out first come, first served
// ran the fine bed 0.7 times as fast on 2 threads as on one; owned blocks, 1.3 times). When it
// is done it takes what is left of the others' blocks. On a shared machine a worker is often
// off its core when a call starts; with a fixed range each, the caller would wait for it to
// be scheduled, every call, three calls a step (a replay on 2 threads beside two builds took
// 1.7 times as long as on one). Here the caller runs the chunks nobody has started, and waits
// only for chunks a worker has.
//
// Between calls the workers spin for a few microseconds (a step lasts 20–200 µs), then sleep
// on a futex (std::atomic::wait).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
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
  // The chunks [0, n) is cut into: chunk c is [n c / k, n (c + 1) / k) with k = chunks(n).
  std::size_t chunks(std::size_t n) const;

  // f(begin, end) on every chunk; the first exception thrown by one is rethrown here once
  // all have ended.
  template <class F> void for_ranges(std::size_t n, F& f) {
    run(n, [](void* ctx, std::size_t, std::size_t b, std::size_t e) { (*static_cast<F*>(ctx))(b, e); }, &f);
  }
  // f(chunk, begin, end): the chunk's place in index order, for per-chunk outputs that are
  // joined in chunk order afterwards (size them with chunks(n)).
  template <class F> void for_slots(std::size_t n, F& f) {
    run(n, [](void* ctx, std::size_t c, std::size_t b, std::size_t e) { (*static_cast<F*>(ctx))(c, b, e); }, &f);
  }

 private:
  using ChunkFn = void (*)(void*, std::size_t, std::size_t, std::size_t);
  void run(std::size_t n, ChunkFn fn, void* ctx);
  void work(std::size_t self);
  // Takes the next chunk of call `generation`, from thread `self`'s block first, then from
  // the others'; false when none is left (or the call has ended).
  bool claim(std::uint32_t generation, std::size_t self, std::size_t& chunk);
  void run_chunk(std::size_t chunk) noexcept;

  std::vector<std::thread> workers_;
  // The call's job: written before claim_ publishes it, stable until its last chunk is done.
  ChunkFn fn_ = nullptr;
  void* ctx_ = nullptr;
  std::size_t n_ = 0, chunks_ = 0;
  // Per thread's block: generation << 32 | end << 16 | next chunk. A chunk is claimed by one
  // compare-exchange, for its own call only (a worker that wakes late cannot take a chunk
  // of the next call). One cache line each.
  struct alignas(64) Block {
    std::atomic<std::uint64_t> claim{0};
  };
  std::unique_ptr<Block[]> blocks_;
  std::atomic<std::uint32_t> generation_{0};  // workers wait for it to change
  std::atomic<std::uint32_t> done_{0};        // chunks of the call finished
  std::atomic<bool> stop_{false};
  std::mutex error_mu_;
  std::exception_ptr error_;
};

}  // namespace rig::sim::detail
