#include "rig/daq/frame_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rig::daq {

std::int64_t byte_time_ns(int baud, int data_bits, bool parity, int stop_bits) {
  const int bits = 1 + data_bits + (parity ? 1 : 0) + stop_bits;
  return static_cast<std::int64_t>(bits) * 1'000'000'000LL / baud;
}

void FrameClock::reset() {
  frame_ = 0;
  anchors_.clear();
}

double FrameClock::period_ns() const {
  if (anchors_.size() < 2) return 0.0;
  const Anchor& a = anchors_.front();
  const Anchor& b = anchors_.back();
  if (b.frame - a.frame < kMinSpanFrames) return 0.0;
  return static_cast<double>(b.t_ns - a.t_ns) / static_cast<double>(b.frame - a.frame);
}

std::optional<std::int64_t> FrameClock::predict(std::uint64_t k) const {
  const double p = period_ns();
  if (p <= 0.0) return std::nullopt;
  // The lower envelope: the anchor that woke the host soonest after its frame is the truest.
  std::int64_t best = std::numeric_limits<std::int64_t>::max();
  for (const Anchor& a : anchors_) {
    const double frames = static_cast<double>(k) - static_cast<double>(a.frame);
    best = std::min(best, a.t_ns + static_cast<std::int64_t>(std::llround(frames * p)));
  }
  return best;
}

void FrameClock::add_anchor(std::uint64_t k, std::int64_t t_ns) {
  // An anchor a period or more from the prediction means the frame count no longer matches
  // the indicator's (a frame lost in noise, a paused stream, another rate): start again.
  // Later by less than that is the host waking late, which the envelope absorbs.
  if (const auto pred = predict(k)) {
    const double p = period_ns();
    const double off = static_cast<double>(t_ns - *pred);
    if (off >= 0.9 * p || off <= -0.5 * p) anchors_.clear();
  }
  anchors_.push_back({k, t_ns});
  if (anchors_.size() > kMaxAnchors) anchors_.pop_front();
}

void FrameClock::stamp(const Read& read, std::span<const std::size_t> bytes_after, std::span<std::int64_t> out) {
  for (std::size_t i = 0; i < bytes_after.size() && i < out.size(); ++i) {
    const std::uint64_t k = frame_++;
    if (read.prompt) {
      out[i] = read.read_ns;
      if (i + 1 == bytes_after.size()) add_anchor(k, read.read_ns);
      continue;
    }
    // The bytes after this frame's end still had to cross the line; every byte of this read
    // arrived after the port was last found empty.
    const std::int64_t upper = read.read_ns - static_cast<std::int64_t>(bytes_after[i]) * byte_ns_;
    const std::int64_t lower = std::min(upper, read.drained_ns > 0 ? read.drained_ns + byte_ns_ : upper);
    const auto pred = predict(k);
    out[i] = pred ? std::clamp(*pred, lower, upper) : upper;
  }
}

}  // namespace rig::daq
