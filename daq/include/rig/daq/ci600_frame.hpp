#pragma once
// CAS CI-600A data frames (CI-605 manual, RS-232 chapter, menu 2206 "frame format"; the
// byte layouts are in daq/README.md). Each format is a pure pair, libsigrok kern.c style:
//   *_valid(bytes)  - true iff `bytes` is exactly one well-formed frame
//   *_parse(bytes)  - the decoded frame, or nullopt when !valid
//   *_prefix_ok     - false as soon as the bytes seen so far cannot start such a frame
//                     (lets the framer drop garbage without waiting for a whole frame)
// There is no checksum in any format, so validity is the byte-position grammar.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rig/daq/weight.hpp"

namespace rig::daq {

enum class FrameFormat { cas22, cas10, and18 };

std::string_view to_string(FrameFormat f);                   // "cas22", "cas10", "and18"
std::optional<FrameFormat> frame_format_from_string(std::string_view s);
std::size_t frame_length(FrameFormat f);                     // 22, 10, 18

// Header bytes 0-1: "ST" stable, "US" unstable, "OL" overload.
enum class Stability { stable, unstable, overload };

// CAS 22-byte byte 7 (lamp byte). Bit 7 is always 1; bits 5 and 2 differ between manuals
// and are deliberately not decoded.
struct LampBits {
  bool stable = false;  // bit 6
  bool hold = false;    // bit 4
  bool print = false;   // bit 3
  bool tare = false;    // bit 1
  bool zero = false;    // bit 0
};
LampBits decode_lamp(std::uint8_t lamp);

struct IndicatorFrame {
  FrameFormat format = FrameFormat::cas22;
  Stability stability = Stability::stable;  // cas10 has no header: stable
  bool net = false;                         // "NT" rather than "GS" (cas10: gross)
  std::optional<std::uint8_t> device_id;    // cas22 byte 6 (binary); absent in cas10/and18
  std::optional<std::uint8_t> lamp;         // cas22 byte 7 (raw)
  LampBits lamp_bits;                       // decoded from `lamp` when present
  std::string weight_text;                  // the 8 weight characters as received
  // The weight in `unit`. nullopt only for an OL frame whose weight field is not a number
  // (the manual does not say what an overloaded indicator puts there, so an OL frame with
  // any printable weight field is accepted rather than lost: it must reach the safety check).
  std::optional<double> weight;
  WeightUnit unit = WeightUnit::kg;
  // Force in newtons (units.hpp). For an OL frame without a numeric weight: +overload
  // (kIndicatorOverload_n, 150 kgf), flagged by stability == overload.
  double force_n = 0.0;

  bool stable() const { return stability == Stability::stable; }
  bool overload() const { return stability == Stability::overload; }
};

using Bytes = std::span<const std::uint8_t>;
inline Bytes as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// CAS 22-byte: "ST,GS,<id><lamp>,<weight8> <unit2>\r\n".
bool cas22_prefix_ok(Bytes b);
bool cas22_valid(Bytes b);
std::optional<IndicatorFrame> cas22_parse(Bytes b);

// CAS 10-byte: "<weight8>\r\n". The frame carries no unit: it is configured (menu 2101
// unit of the indicator; SoilRig default kg).
bool cas10_prefix_ok(Bytes b);
bool cas10_valid(Bytes b);
std::optional<IndicatorFrame> cas10_parse(Bytes b, WeightUnit unit = WeightUnit::kg);

// AND 18-byte: "ST,GS,<weight8><unit2>\r\n", e.g. "ST,GS,000013.5kg\r\n".
bool and18_prefix_ok(Bytes b);
bool and18_valid(Bytes b);
std::optional<IndicatorFrame> and18_parse(Bytes b);

// Dispatch on the format.
bool frame_prefix_ok(FrameFormat f, Bytes b);
bool frame_valid(FrameFormat f, Bytes b);
std::optional<IndicatorFrame> frame_parse(FrameFormat f, Bytes b, WeightUnit cas10_unit = WeightUnit::kg);

// Encoders (for the emulators and tests): a frame that *_parse decodes back. `weight_text`
// must be 8 characters.
std::string encode_cas22(Stability s, bool net, std::uint8_t device_id, std::uint8_t lamp,
                         std::string_view weight_text, WeightUnit unit);
std::string encode_cas10(std::string_view weight_text);
std::string encode_and18(Stability s, bool net, std::string_view weight_text, WeightUnit unit);

}  // namespace rig::daq
