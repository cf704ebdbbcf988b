#pragma once
// CAS CI-600A output frames, encoded byte-exactly as the CI-605 manual's RS-232 chapter
// gives them (menu 2206). Pure functions: the emulator's I/O code only moves the bytes
// these return. An independent implementation on purpose, the weight field included: it
// shares no code with rig::daq, whose parsers are tested against it - an emulator that
// shared the parser's code could not catch a parser bug.
#include <cstdint>
#include <string>
#include <string_view>

namespace rig::emulate {

enum class FrameFormat { cas22, cas10, and18 };   // menu 2206
enum class Padding { space, zero };               // leading spaces or zeros in the weight
enum class WeightUnit { kg, g, lb, t };
enum class Stability { stable, unstable, overload };  // "ST" / "US" / "OL"

FrameFormat parse_frame_format(std::string_view s);  // "cas22" | "cas10" | "and18"
Padding parse_padding(std::string_view s);           // "space" | "zero"
WeightUnit parse_weight_unit(std::string_view s);    // "kg" | "g" | "lb" | "t"
std::string_view to_string(FrameFormat f);
std::string_view to_string(Padding p);
std::string_view to_string(WeightUnit u);

// Bytes of one frame: 22, 10 or 18.
std::size_t frame_length(FrameFormat f);

// Newtons per display unit (1 kgf = 9.80665 N; lb is the international pound-force;
// t the metric tonne-force).
double newtons_per_unit(WeightUnit u);
// The display division the rig's 20 gf resolution gives in each unit: 0.02 kg, 20 g,
// 0.05 lb (0.0441 lb rounded up to a division an indicator offers), 0.00002 t.
double default_resolution(WeightUnit u);
// Decimal places a division needs: 0.02 -> 2, 20 -> 0, 0.1 -> 1, 0.00002 -> 5.
int decimals_for(double resolution);

// Lamp byte (byte 7 of the 22-byte frame). CI-605 manual: bit7 always 1, bit6 stable,
// bit4 hold, bit3 print, bit1 tare, bit0 zero; bit5 and bit2 differ between editions.
// A real capture of a CI-600A (no load, stable, at zero) has 0xC5, i.e. bit2 set as
// well: `extra_bits` lets the emulator reproduce that (default 0x04).
inline constexpr std::uint8_t kLampAlways = 0x80;
inline constexpr std::uint8_t kLampStable = 0x40;
inline constexpr std::uint8_t kLampHold = 0x10;
inline constexpr std::uint8_t kLampPrint = 0x08;
inline constexpr std::uint8_t kLampTare = 0x02;
inline constexpr std::uint8_t kLampZero = 0x01;

struct FrameContent {
  Stability stability = Stability::stable;
  bool net = false;           // "NT" (tare active) instead of "GS"
  bool at_zero = false;       // zero lamp (gross reading at the zero point)
  std::uint8_t device_id = 0; // binary in byte 6; 0x2C (',') is legal
  std::uint8_t lamp_extra_bits = 0x04;
  long long counts = 0;       // displayed weight in divisions (weight = counts * resolution)
};

struct FrameStyle {
  FrameFormat format = FrameFormat::cas22;
  Padding padding = Padding::space;
  WeightUnit unit = WeightUnit::kg;
  double resolution = 0.02;  // display division in `unit`
};

// The 8-character weight field, written here rather than taken from rig::daq (see the
// top of this file). Space padding right-aligns the number with the sign
// next to the digits ("   -1.24", "    0.00"); zero padding puts the sign in the first
// position and fills with zeros ("-0001.24", "00001.24", like the AND example
// "000013.5"). Values that do not fit are clamped to the largest that does.
std::string format_weight(long long counts, double resolution, Padding padding);

// Two-character unit field: "kg", " g", "lb", "t ".
std::string_view unit_field(WeightUnit u);
std::string_view stability_field(Stability s);  // "ST" | "US" | "OL"

std::uint8_t lamp_byte(const FrameContent& c);

// One complete frame, CR LF included.
//   cas22: 0-1 ST/US/OL, 2 ',', 3-4 GS/NT, 5 ',', 6 device id, 7 lamp, 8 ',',
//          9-16 weight, 17 ' ', 18-19 unit, 20-21 CR LF
//   cas10: 0-7 weight, 8-9 CR LF
//   and18: "ST,GS," weight(8) unit(2) CR LF, e.g. "ST,GS,000013.5kg\r\n"
std::string encode_frame(const FrameStyle& style, const FrameContent& c);

}  // namespace rig::emulate
