#pragma once
// Fixed-memory latency histogram (frame arrival -> commit), 0.1 ms buckets up to 10 s,
// so a daemon running for months keeps p50/p99 without storing every sample.
#include <array>
#include <cstdint>

namespace rig::db {

struct LatencySummary {
  std::uint64_t count = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

class LatencyHistogram {
 public:
  static constexpr double kBucketMs = 0.1;
  static constexpr std::size_t kBuckets = 100'000;  // 10 s; later values land in the last one

  void add(std::int64_t latency_ns, std::uint64_t count = 1);
  void reset();
  LatencySummary summary() const;  // percentiles at bucket resolution, max exact

 private:
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace rig::db
