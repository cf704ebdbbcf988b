// FrameClock against a simulated CI-600A stream whose true arrival times are known: a frame
// every A/D period (200/s), 22 bytes each at 115200 baud 8N1, read the way daq::Indicator
// reads with read_hold: a prompt read when data arrives (the host waking a little late),
// then held reads every hold, an anchor again after 100 ms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "rig/daq/frame_clock.hpp"

using rig::daq::byte_time_ns;
using rig::daq::FrameClock;

TEST(FrameClock, ByteTimeCountsStartParityAndStopBits) {
  EXPECT_EQ(byte_time_ns(115200, 8, false, 1), 86'805);  // 10 bits
  EXPECT_EQ(byte_time_ns(9600, 7, true, 1), 1'041'666);  // 7E1: 10 bits
  EXPECT_EQ(byte_time_ns(9600, 7, true, 2), 1'145'833);  // 7O2: 11 bits
}

TEST(FrameClock, PromptReadsKeepTheReadTime) {
  FrameClock c(byte_time_ns(115200, 8, false, 1));
  const std::vector<std::size_t> after{22, 0};
  std::vector<std::int64_t> out(2);
  c.stamp({1'000'000'000, 0, true}, after, out);
  EXPECT_EQ(out[0], 1'000'000'000);
  EXPECT_EQ(out[1], 1'000'000'000);
  EXPECT_EQ(c.anchors(), 1u);  // the read's last frame only
}

TEST(FrameClock, HeldReadWithoutHistoryUsesTheLineTime) {
  const std::int64_t b = byte_time_ns(115200, 8, false, 1);
  FrameClock c(b);
  const std::vector<std::size_t> after{44, 22, 0};
  std::vector<std::int64_t> out(3);
  c.stamp({2'000'000'000, 1'980'000'000, false}, after, out);
  // No period known yet: each frame at the latest it can have ended.
  EXPECT_EQ(out[0], 2'000'000'000 - 44 * b);
  EXPECT_EQ(out[1], 2'000'000'000 - 22 * b);
  EXPECT_EQ(out[2], 2'000'000'000);
}

namespace {
constexpr std::int64_t kPeriodNs = 5'000'000;  // A/D 200/s, interval 0
constexpr std::size_t kFrameBytes = 22;

struct Stream {
  std::int64_t byte_ns = byte_time_ns(115200, 8, false, 1);
  std::vector<std::int64_t> end_ns;  // true arrival of each frame's last byte
  // Bytes of frame i arrived by time t (its bytes cross the line in the kFrameBytes byte
  // times before its end).
  std::size_t bytes_by(std::size_t i, std::int64_t t) const {
    const std::int64_t first = end_ns[i] - static_cast<std::int64_t>(kFrameBytes - 1) * byte_ns;
    if (t < first) return 0;
    return std::min<std::size_t>(kFrameBytes, static_cast<std::size_t>((t - first) / byte_ns) + 1);
  }
};

struct Errors {
  std::vector<double> held_us, naive_us;
  std::size_t reads = 0, frames = 0;
};

// Reads `s` as the driver does: returns each held frame's stamp error and what stamping it
// with its read's time (a per-frame reader's rule) would have been off by.
Errors replay(const Stream& s, std::int64_t hold_ns, std::uint32_t seed, std::size_t warmup_frames = 40) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int64_t> wake_ns(20'000, 300'000);  // the host waking late
  FrameClock clock(s.byte_ns);
  Errors e;
  std::size_t next = 0;       // the first frame not wholly read yet
  std::size_t partial = 0;    // its bytes already read
  std::int64_t drained = 0, last_anchor = -1'000'000'000;
  bool prompt = true;
  std::int64_t t = 0;
  while (next < s.end_ns.size()) {
    if (prompt) t = s.end_ns[next] + wake_ns(rng);  // woken by the frame's end (whole frames on a pty)
    else t += hold_ns;
    std::vector<std::size_t> ends;  // byte offsets (within this read) of frame ends
    std::size_t bytes = 0;
    std::size_t i = next;
    std::size_t got_partial = 0;
    while (i < s.end_ns.size()) {
      const std::size_t by = s.bytes_by(i, t);
      const std::size_t fresh = by - (i == next ? partial : 0);
      if (by == 0) break;
      bytes += fresh;
      if (by < kFrameBytes) {
        got_partial = by;
        break;
      }
      ends.push_back(bytes);
      ++i;
    }
    if (bytes == 0) {  // nothing came in the hold: wait for data
      drained = t;
      prompt = true;
      continue;
    }
    std::vector<std::size_t> after;
    for (auto end : ends) after.push_back(bytes - end);
    std::vector<std::int64_t> out(after.size());
    clock.stamp({t, drained, prompt}, after, out);
    ++e.reads;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const std::size_t f = next + k;
      ++e.frames;
      if (!prompt && f >= warmup_frames) {
        e.held_us.push_back(std::abs(out[k] - s.end_ns[f]) / 1e3);
        e.naive_us.push_back((t - s.end_ns[f]) / 1e3);
      }
    }
    next = i;
    partial = got_partial;
    drained = t;
    if (prompt && !ends.empty() && partial == 0) last_anchor = t;
    prompt = (prompt && partial > 0) || (!prompt && t - last_anchor >= 100'000'000);
  }
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

Stream periodic(std::size_t frames, std::int64_t period_ns, std::int64_t t0 = 1'000'000'000) {
  Stream s;
  for (std::size_t k = 0; k < frames; ++k) s.end_ns.push_back(t0 + static_cast<std::int64_t>(k) * period_ns);
  return s;
}
}  // namespace

// The claim behind read_hold: a fifth of the reads, and each frame still stamped to its
// arrival within the host's wake-up jitter (here up to 0.3 ms), where the read's own time
// would be off by up to the hold. Measured: 572 reads for 2000 frames, held frames off by a
// median 40-50 us (max 0.15-0.45 ms), against a median 5.3 ms for the read's time.
TEST(FrameClock, HeldFramesKeepTheirArrivalTimes) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Stream s = periodic(2000, kPeriodNs);  // 10 s
    const Errors e = replay(s, 20'000'000, seed);
    ASSERT_GT(e.held_us.size(), 1000u);
    EXPECT_EQ(e.frames, s.end_ns.size());
    EXPECT_LT(e.reads * 3, e.frames) << "reads " << e.reads;  // ~4.3 frames a read
    std::printf("seed %u: %zu reads for %zu frames, held frames off by median %.0f us, max %.0f us (read time: median %.0f us)\n", seed, e.reads, e.frames, median(e.held_us), max_of(e.held_us), median(e.naive_us));
    EXPECT_LT(median(e.held_us), 100.0) << "seed " << seed;
    EXPECT_LT(max_of(e.held_us), 500.0) << "seed " << seed;  // the worst wake-up (0.3 ms) and the period's error
    EXPECT_GT(median(e.naive_us), 5000.0);  // what the estimate is for
  }
}

// The indicator's crystal is not the host's: a period 0.05 % long is tracked, not assumed.
TEST(FrameClock, TracksTheIndicatorsOwnPeriod) {
  const Stream s = periodic(2000, kPeriodNs + 2'500);
  const Errors e = replay(s, 20'000'000, 7);
  EXPECT_LT(median(e.held_us), 100.0);
  EXPECT_LT(max_of(e.held_us), 500.0);
}

// A frame lost on the line (noise) shifts the frame count: the next anchor shows it, the
// history is dropped, and the stamps are good again after it. Until then they stay within
// what the read allows (never later than the read, never before the port was last empty).
TEST(FrameClock, RecoversFromALostFrame) {
  Stream s = periodic(2000, kPeriodNs);
  s.end_ns.erase(s.end_ns.begin() + 1000);
  const Errors e = replay(s, 20'000'000, 11);
  EXPECT_LT(max_of(e.held_us), 20'000.0 + 1.0);  // bounded by the hold
  // Good again well after the loss: the frames from index ~1100 (0.5 s later) on.
  std::vector<double> late(e.held_us.end() - 600, e.held_us.end());
  EXPECT_LT(median(late), 100.0);
  EXPECT_LT(max_of(late), 500.0);
}
