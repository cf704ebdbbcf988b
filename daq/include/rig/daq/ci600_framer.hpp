#pragma once
// Turns the CI-600A's byte stream into frames and command replies. Bytes are pushed in as
// they arrive (any chunking); the framer slides one byte at a time over garbage until a
// valid frame or reply starts at the head of its buffer (libsigrok serial-dmm style), so
// it resynchronises after noise, copes with frames split across reads, and drops a
// truncated frame when a new one starts inside it. Discarded bytes are counted.
#include <cstdint>
#include <variant>
#include <vector>

#include "rig/daq/ci600_command.hpp"
#include "rig/daq/ci600_frame.hpp"

namespace rig::daq {

class IndicatorFramer {
 public:
  using Event = std::variant<IndicatorFrame, CommandReply>;

  // `seven_bit_data`: the port runs a 7-bit framing (7E1, 7O1, 7O2). Bit 7 of the CAS
  // 22-byte lamp byte ("bit7=1") cannot cross such a link, so the framer restores it before
  // checking; the binary device ID likewise arrives as its low 7 bits.
  explicit IndicatorFramer(FrameFormat format, WeightUnit cas10_unit = WeightUnit::kg,
                           bool accept_replies = true, bool seven_bit_data = false);

  // Appends the events completed by `bytes` to `out` (in stream order).
  void push(Bytes bytes, std::vector<Event>& out);
  std::vector<Event> push(Bytes bytes);

  FrameFormat format() const { return format_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t replies() const { return replies_; }
  std::uint64_t discarded_bytes() const { return discarded_; }
  std::size_t buffered_bytes() const { return buf_.size() - head_; }
  void reset();  // forget buffered bytes (e.g. after reopening the port); counters stay

 private:
  void scan(std::vector<Event>& out);

  FrameFormat format_;
  WeightUnit cas10_unit_;
  bool accept_replies_;
  bool seven_bit_;
  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  std::uint64_t frames_ = 0, replies_ = 0, discarded_ = 0;
};

}  // namespace rig::daq
