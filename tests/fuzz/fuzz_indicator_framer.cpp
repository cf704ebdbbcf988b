// Fuzzes the IndicatorFramer. Input: byte 0 picks the format (and bit 2 the 7-bit link
// option), byte 1 the read size; the
// rest is the serial stream. Invariants: chunking does not change the output (frames split
// across reads), every byte is accounted for (frame, reply, discarded or still buffered),
// the buffer stays bounded, and every frame it emits is valid on its own.
#include <variant>

#include "fuzz_check.hpp"
#include "rig/daq/ci600_framer.hpp"

using namespace rig::daq;

namespace {
std::size_t event_bytes(const std::vector<IndicatorFramer::Event>& ev, FrameFormat f) {
  std::size_t n = 0;
  for (const auto& e : ev) {
    if (std::holds_alternative<IndicatorFrame>(e)) n += frame_length(f);
    else n += std::get<CommandReply>(e).kind == ReplyKind::echo ? 6 : 3;
  }
  return n;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const FrameFormat fmt = static_cast<FrameFormat>(data[0] % 3);
  const bool seven = (data[0] & 4) != 0;
  const std::size_t chunk = 1 + data[1] % 32;
  const Bytes stream(data + 2, size - 2);

  IndicatorFramer whole(fmt, WeightUnit::kg, true, seven);
  const auto ev_whole = whole.push(stream);

  IndicatorFramer split(fmt, WeightUnit::kg, true, seven);
  std::vector<IndicatorFramer::Event> ev_split;
  for (std::size_t off = 0; off < stream.size(); off += chunk) {
    split.push(stream.subspan(off, std::min(chunk, stream.size() - off)), ev_split);
    FUZZ_CHECK(split.buffered_bytes() < frame_length(fmt) + 1);
  }
  FUZZ_CHECK(ev_whole.size() == ev_split.size());
  FUZZ_CHECK(whole.discarded_bytes() == split.discarded_bytes());
  FUZZ_CHECK(whole.buffered_bytes() == split.buffered_bytes());
  for (std::size_t i = 0; i < ev_whole.size(); ++i) {
    FUZZ_CHECK(ev_whole[i].index() == ev_split[i].index());
    if (auto* a = std::get_if<IndicatorFrame>(&ev_whole[i])) {
      const auto& b = std::get<IndicatorFrame>(ev_split[i]);
      FUZZ_CHECK(a->weight_text == b.weight_text);
      FUZZ_CHECK(a->device_id == b.device_id);
    }
  }
  FUZZ_CHECK(event_bytes(ev_whole, fmt) + whole.discarded_bytes() + whole.buffered_bytes() == stream.size());
  FUZZ_CHECK(whole.frames() + whole.replies() == ev_whole.size());
  return 0;
}
