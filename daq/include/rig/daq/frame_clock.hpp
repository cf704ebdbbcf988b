#pragma once
// When did each indicator frame arrive, when the port is read in batches?
//
// Reading the CI-600A's stream on every frame costs the daemon a wake-up per frame (200 a
// second at A/D 200/s, menu 2202): most of its CPU. Reading every few tens of ms instead
// leaves the frames of one read without their own arrival time. This estimator gives them
// one from two facts:
// - bounds: a frame whose last byte is followed by `bytes_after` bytes in a read that
//   returned at read_ns cannot have ended later than read_ns - bytes_after * byte time, nor
//   before the port was last found empty (every byte of the read arrived after that);
// - the indicator's own clock: in stream mode it sends a frame every A/D period, so a frame
//   arrived one period after the one before it. Reads made the moment data arrived
//   ("prompt" reads: the reader was waiting on an empty port) stamp their frames exactly as
//   a per-frame reader does; these are the anchors. Every other frame is the earliest time
//   the anchors give it (an anchor plus the frames since times the period measured between
//   anchors: the least-delayed anchor wins), held within its bounds.
// A lost frame or a changed rate shows as an anchor far off the prediction: the history is
// then dropped and the estimate starts again from that anchor.
// Pure: no clock is read here; the driver passes the read times in.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>

namespace rig::daq {

// The time one character occupies the line: start bit, data bits, parity bit, stop bits.
std::int64_t byte_time_ns(int baud, int data_bits, bool parity, int stop_bits);

class FrameClock {
 public:
  struct Read {
    std::int64_t read_ns = 0;        // when the read returned
    std::int64_t drained_ns = 0;     // when a read last found the port empty (0: never)
    bool prompt = false;             // it returned as soon as data arrived on an empty port
  };

  explicit FrameClock(std::int64_t byte_ns) : byte_ns_(byte_ns) {}

  // Stamps the frames completed by one read, in stream order: bytes_after[i] is how many of
  // the read's bytes follow frame i's last byte; out[i] gets its arrival time. A prompt
  // read's frames get the read's time (as a per-frame reader gives them: the host cannot
  // tell them apart), its last frame becomes an anchor.
  void stamp(const Read& read, std::span<const std::size_t> bytes_after, std::span<std::int64_t> out);

  // The frame period measured between anchors (0 until they span kMinSpanFrames).
  double period_ns() const;
  std::size_t anchors() const { return anchors_.size(); }
  // When the newest anchor arrived (0: none since reset()).
  std::int64_t last_anchor_ns() const { return anchors_.empty() ? 0 : anchors_.back().t_ns; }
  // Forget the history (the port was reopened).
  void reset();

  static constexpr std::size_t kMaxAnchors = 64;
  static constexpr std::uint64_t kMinSpanFrames = 16;

 private:
  struct Anchor {
    std::uint64_t frame;
    std::int64_t t_ns;
  };
  // The earliest time the anchors allow for frame k (each anchor is its frame's time plus
  // the host's wake-up latency, never less), or nullopt without a period yet.
  std::optional<std::int64_t> predict(std::uint64_t k) const;
  void add_anchor(std::uint64_t k, std::int64_t t_ns);

  std::int64_t byte_ns_;
  std::uint64_t frame_ = 0;     // index of the next frame
  std::deque<Anchor> anchors_;  // oldest first
};

}  // namespace rig::daq
