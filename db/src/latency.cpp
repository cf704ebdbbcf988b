#include "rig/db/latency.hpp"

#include <algorithm>
#include <cmath>

namespace rig::db {

void LatencyHistogram::add(std::int64_t latency_ns, std::uint64_t count) {
  if (latency_ns < 0) latency_ns = 0;
  const auto b = std::min<std::size_t>(static_cast<std::size_t>(latency_ns / 100'000), kBuckets - 1);
  buckets_[b] += count;
  count_ += count;
  max_ns_ = std::max(max_ns_, latency_ns);
}

void LatencyHistogram::reset() {
  buckets_.fill(0);
  count_ = 0;
  max_ns_ = 0;
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_;
  s.max_ms = static_cast<double>(max_ns_) * 1e-6;
  if (count_ == 0) return s;
  // Percentile = upper edge of the bucket holding the q-th sample (a conservative figure),
  // capped by the exact maximum.
  auto pct = [&](double q) {
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBuckets; ++i) {
      seen += buckets_[i];
      if (seen >= rank && seen > 0) return std::min(static_cast<double>(i + 1) * kBucketMs, s.max_ms);
    }
    return s.max_ms;
  };
  s.p50_ms = pct(0.50);
  s.p99_ms = pct(0.99);
  return s;
}

}  // namespace rig::db
