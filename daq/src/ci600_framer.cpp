#include "rig/daq/ci600_framer.hpp"

#include <algorithm>
#include <array>

namespace rig::daq {

IndicatorFramer::IndicatorFramer(FrameFormat format, WeightUnit cas10_unit, bool accept_replies, bool seven_bit_data)
    : format_(format), cas10_unit_(cas10_unit), accept_replies_(accept_replies), seven_bit_(seven_bit_data) {}

void IndicatorFramer::reset() {
  buf_.clear();
  head_ = 0;
}

std::vector<IndicatorFramer::Event> IndicatorFramer::push(Bytes bytes) {
  std::vector<Event> out;
  push(bytes, out);
  return out;
}

void IndicatorFramer::push(Bytes bytes, std::vector<Event>& out) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  scan(out);
  // Compact: the buffer never holds more than one frame's worth of undecided bytes.
  if (head_ > 0) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
}

void IndicatorFramer::scan(std::vector<Event>& out) {
  const std::size_t flen = frame_length(format_);
  while (head_ < buf_.size()) {
    const Bytes view(buf_.data() + head_, buf_.size() - head_);
    // 7-bit link: restore the lamp byte's bit 7 in a copy of the candidate (CAS 22 byte 7).
    std::array<std::uint8_t, 22> fixed{};
    Bytes cand = view.first(std::min(view.size(), flen));
    if (seven_bit_ && format_ == FrameFormat::cas22 && cand.size() > 7) {
      std::copy(cand.begin(), cand.end(), fixed.begin());
      fixed[7] |= 0x80;
      cand = Bytes(fixed.data(), cand.size());
    }
    // 1. A whole frame at the head?
    if (cand.size() == flen) {
      if (auto fr = frame_parse(format_, cand, cas10_unit_)) {
        out.emplace_back(std::move(*fr));
        ++frames_;
        head_ += flen;
        continue;
      }
    }
    // 2. A whole command reply at the head? ("!\r\n", "?\r\n", "ddXX\r\n")
    if (accept_replies_) {
      bool matched = false;
      for (std::size_t n : {std::size_t{3}, kMaxReplyLength}) {
        if (view.size() >= n) {
          if (auto r = reply_parse(view.first(n))) {
            out.emplace_back(std::move(*r));
            ++replies_;
            head_ += n;
            matched = true;
            break;
          }
        }
      }
      if (matched) continue;
    }
    // 3. Could the head still grow into a frame or a reply? Then wait for more bytes.
    const bool frame_maybe = view.size() < flen && frame_prefix_ok(format_, cand);
    const bool reply_maybe = accept_replies_ && view.size() < kMaxReplyLength && reply_prefix_ok(view);
    if (frame_maybe || reply_maybe) break;
    // 4. Garbage (or the remains of a truncated frame): slide one byte.
    ++head_;
    ++discarded_;
  }
}

}  // namespace rig::daq
