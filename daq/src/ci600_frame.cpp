// CAS CI-600A frame grammars, byte by byte, as the CI-605 manual's RS-232 chapter gives
// them (menu 2206 selects the format); daq/README.md lists the byte layouts.
#include "rig/daq/ci600_frame.hpp"

#include "rig/common/units.hpp"

namespace rig::daq {
namespace {

constexpr std::uint8_t CR = 0x0D;
constexpr std::uint8_t LF = 0x0A;

// Characters that may appear in the 8-byte weight field: padding, sign, digits, point.
bool weight_char(std::uint8_t c) {
  return c == ' ' || c == '+' || c == '-' || c == '.' || (c >= '0' && c <= '9');
}
bool printable(std::uint8_t c) { return c >= 0x20 && c <= 0x7E; }

// Header "ST" | "US" | "OL" (bytes 0-1). Checks as many of the two bytes as are present.
bool header_prefix_ok(Bytes b) {
  if (b.empty()) return true;
  const std::uint8_t c0 = b[0];
  if (c0 != 'S' && c0 != 'U' && c0 != 'O') return false;
  if (b.size() < 2) return true;
  return (c0 == 'S' && b[1] == 'T') || (c0 == 'U' && b[1] == 'S') || (c0 == 'O' && b[1] == 'L');
}
Stability header_stability(Bytes b) {
  return b[0] == 'S' ? Stability::stable : b[0] == 'U' ? Stability::unstable : Stability::overload;
}

// "GS" | "NT" (bytes 3-4 in both CAS 22 and AND 18).
bool gross_net_ok(std::uint8_t c0, std::optional<std::uint8_t> c1) {
  if (c0 != 'G' && c0 != 'N') return false;
  if (!c1) return true;
  return (c0 == 'G' && *c1 == 'S') || (c0 == 'N' && *c1 == 'T');
}

// Unit bytes: "kg" | " g" | "lb" | "t ". Checks as many of the two as are present.
bool unit_prefix_ok(std::uint8_t c0, std::optional<std::uint8_t> c1) {
  if (c0 != 'k' && c0 != ' ' && c0 != 'l' && c0 != 't') return false;
  if (!c1) return true;
  return (c0 == 'k' && *c1 == 'g') || (c0 == ' ' && *c1 == 'g') || (c0 == 'l' && *c1 == 'b') ||
         (c0 == 't' && *c1 == ' ');
}

std::optional<std::uint8_t> at(Bytes b, std::size_t i) {
  if (i < b.size()) return b[i];
  return std::nullopt;
}

std::string_view text(Bytes b, std::size_t pos, std::size_t n) {
  return {reinterpret_cast<const char*>(b.data()) + pos, n};
}

// The weight field: numeric for ST/US; for OL any printable text is accepted (see header).
bool weight_field_ok(Bytes b, std::size_t pos, Stability s) {
  const auto f = text(b, pos, 8);
  if (parse_weight_field(f)) return true;
  if (s != Stability::overload) return false;
  for (char c : f)
    if (!printable(static_cast<std::uint8_t>(c))) return false;
  return true;
}

void fill_weight(IndicatorFrame& fr, Bytes b, std::size_t pos) {
  fr.weight_text = std::string(text(b, pos, 8));
  fr.weight = parse_weight_field(fr.weight_text);
  fr.force_n = fr.weight ? to_newtons(*fr.weight, fr.unit) : common::kIndicatorOverload_n;
}

}  // namespace

std::string_view to_string(FrameFormat f) {
  switch (f) {
    case FrameFormat::cas22: return "cas22";
    case FrameFormat::cas10: return "cas10";
    case FrameFormat::and18: return "and18";
  }
  return "cas22";
}

std::optional<FrameFormat> frame_format_from_string(std::string_view s) {
  if (s == "cas22") return FrameFormat::cas22;
  if (s == "cas10") return FrameFormat::cas10;
  if (s == "and18") return FrameFormat::and18;
  return std::nullopt;
}

std::size_t frame_length(FrameFormat f) {
  switch (f) {
    case FrameFormat::cas22: return 22;
    case FrameFormat::cas10: return 10;
    case FrameFormat::and18: return 18;
  }
  return 22;
}

LampBits decode_lamp(std::uint8_t lamp) {
  // CI-605 manual, RS-232 chapter, byte 7: bit7=1, bit6 stable, bit4 hold, bit3 print,
  // bit1 tare, bit0 zero (bit5 and bit2 differ between manual editions: not relied on).
  return LampBits{(lamp & 0x40) != 0, (lamp & 0x10) != 0, (lamp & 0x08) != 0, (lamp & 0x02) != 0,
                  (lamp & 0x01) != 0};
}

// ---------------------------------------------------------------- CAS 22-byte
bool cas22_prefix_ok(Bytes b) {
  if (b.size() > 22) return false;
  if (!header_prefix_ok(b.first(std::min<std::size_t>(b.size(), 2)))) return false;  // 0-1 ST|US|OL
  if (b.size() > 2 && b[2] != ',') return false;                                      // 2 ','
  if (b.size() > 3 && !gross_net_ok(b[3], at(b, 4))) return false;                    // 3-4 GS|NT
  if (b.size() > 5 && b[5] != ',') return false;                                      // 5 ','
  // 6: device ID, one binary byte: every value is legal (0x2C too: never split on ',').
  if (b.size() > 7 && (b[7] & 0x80) == 0) return false;  // 7: lamp byte, bit7 always 1
  if (b.size() > 8 && b[8] != ',') return false;          // 8 ','
  const bool ol = b.size() >= 2 && b[0] == 'O';
  for (std::size_t i = 9; i < 17 && i < b.size(); ++i)  // 9-16 weight (OL: any printable)
    if (!(ol ? printable(b[i]) : weight_char(b[i]))) return false;
  if (b.size() > 17 && b[17] != ' ') return false;                   // 17 ' '
  if (b.size() > 18 && !unit_prefix_ok(b[18], at(b, 19))) return false;  // 18-19 unit
  if (b.size() > 20 && b[20] != CR) return false;                    // 20 CR
  if (b.size() > 21 && b[21] != LF) return false;                    // 21 LF
  return true;
}

bool cas22_valid(Bytes b) {
  if (b.size() != 22 || !cas22_prefix_ok(b)) return false;
  return weight_field_ok(b, 9, header_stability(b));  // 9-16: a number (or OL text)
}

std::optional<IndicatorFrame> cas22_parse(Bytes b) {
  if (!cas22_valid(b)) return std::nullopt;
  IndicatorFrame fr;
  fr.format = FrameFormat::cas22;
  fr.stability = header_stability(b);
  fr.net = b[3] == 'N';
  fr.device_id = b[6];
  fr.lamp = b[7];
  fr.lamp_bits = decode_lamp(b[7]);
  fr.unit = *parse_unit_field(text(b, 18, 2));
  fill_weight(fr, b, 9);
  return fr;
}

// ---------------------------------------------------------------- CAS 10-byte
bool cas10_prefix_ok(Bytes b) {
  if (b.size() > 10) return false;
  for (std::size_t i = 0; i < 8 && i < b.size(); ++i)  // 0-7 weight, same 8 chars as CAS 22
    if (!weight_char(b[i])) return false;
  if (b.size() > 8 && b[8] != CR) return false;  // 8 CR
  if (b.size() > 9 && b[9] != LF) return false;  // 9 LF
  return true;
}

bool cas10_valid(Bytes b) {
  return b.size() == 10 && cas10_prefix_ok(b) && parse_weight_field(text(b, 0, 8)).has_value();
}

std::optional<IndicatorFrame> cas10_parse(Bytes b, WeightUnit unit) {
  if (!cas10_valid(b)) return std::nullopt;
  IndicatorFrame fr;
  fr.format = FrameFormat::cas10;
  fr.stability = Stability::stable;  // no status in this format: treated as stable, gross
  fr.net = false;
  fr.unit = unit;
  fill_weight(fr, b, 0);
  return fr;
}

// ---------------------------------------------------------------- AND 18-byte
bool and18_prefix_ok(Bytes b) {
  if (b.size() > 18) return false;
  if (!header_prefix_ok(b.first(std::min<std::size_t>(b.size(), 2)))) return false;  // 0-1 ST|US|OL
  if (b.size() > 2 && b[2] != ',') return false;                                      // 2 ','
  if (b.size() > 3 && !gross_net_ok(b[3], at(b, 4))) return false;                    // 3-4 GS|NT
  if (b.size() > 5 && b[5] != ',') return false;                                      // 5 ','
  const bool ol = b.size() >= 2 && b[0] == 'O';
  for (std::size_t i = 6; i < 14 && i < b.size(); ++i)  // 6-13 weight (OL: any printable)
    if (!(ol ? printable(b[i]) : weight_char(b[i]))) return false;
  if (b.size() > 14 && !unit_prefix_ok(b[14], at(b, 15))) return false;  // 14-15 unit
  if (b.size() > 16 && b[16] != CR) return false;                       // 16 CR
  if (b.size() > 17 && b[17] != LF) return false;                       // 17 LF
  return true;
}

bool and18_valid(Bytes b) {
  if (b.size() != 18 || !and18_prefix_ok(b)) return false;
  return weight_field_ok(b, 6, header_stability(b));
}

std::optional<IndicatorFrame> and18_parse(Bytes b) {
  if (!and18_valid(b)) return std::nullopt;
  IndicatorFrame fr;
  fr.format = FrameFormat::and18;
  fr.stability = header_stability(b);
  fr.net = b[3] == 'N';
  fr.unit = *parse_unit_field(text(b, 14, 2));
  fill_weight(fr, b, 6);
  return fr;
}

// ---------------------------------------------------------------- dispatch
bool frame_prefix_ok(FrameFormat f, Bytes b) {
  switch (f) {
    case FrameFormat::cas22: return cas22_prefix_ok(b);
    case FrameFormat::cas10: return cas10_prefix_ok(b);
    case FrameFormat::and18: return and18_prefix_ok(b);
  }
  return false;
}

bool frame_valid(FrameFormat f, Bytes b) {
  switch (f) {
    case FrameFormat::cas22: return cas22_valid(b);
    case FrameFormat::cas10: return cas10_valid(b);
    case FrameFormat::and18: return and18_valid(b);
  }
  return false;
}

std::optional<IndicatorFrame> frame_parse(FrameFormat f, Bytes b, WeightUnit cas10_unit) {
  switch (f) {
    case FrameFormat::cas22: return cas22_parse(b);
    case FrameFormat::cas10: return cas10_parse(b, cas10_unit);
    case FrameFormat::and18: return and18_parse(b);
  }
  return std::nullopt;
}

// ---------------------------------------------------------------- encoders
namespace {
std::string_view header_text(Stability s) {
  return s == Stability::stable ? "ST" : s == Stability::unstable ? "US" : "OL";
}
}  // namespace

std::string encode_cas22(Stability s, bool net, std::uint8_t device_id, std::uint8_t lamp,
                         std::string_view weight_text, WeightUnit unit) {
  std::string f;
  f.reserve(22);
  f += header_text(s);
  f += ',';
  f += net ? "NT" : "GS";
  f += ',';
  f += static_cast<char>(device_id);
  f += static_cast<char>(lamp | 0x80);
  f += ',';
  f += weight_text;
  f += ' ';
  f += unit_field(unit);
  f += "\r\n";
  return f;
}

std::string encode_cas10(std::string_view weight_text) { return std::string(weight_text) + "\r\n"; }

std::string encode_and18(Stability s, bool net, std::string_view weight_text, WeightUnit unit) {
  std::string f;
  f += header_text(s);
  f += ',';
  f += net ? "NT" : "GS";
  f += ',';
  f += weight_text;
  f += unit_field(unit);
  f += "\r\n";
  return f;
}

}  // namespace rig::daq
