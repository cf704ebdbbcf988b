// CI-600A command type 1 (CI-605 manual, RS-232 chapter, menu 2207; ASCII device id dd).
#include "rig/daq/ci600_command.hpp"

#include <cstdio>

#include "rig/daq/errors.hpp"

namespace rig::daq {
namespace {
constexpr std::uint8_t CR = 0x0D;
constexpr std::uint8_t LF = 0x0A;
bool digit(std::uint8_t c) { return c >= '0' && c <= '9'; }
bool upper(std::uint8_t c) { return c >= 'A' && c <= 'Z'; }
}  // namespace

std::string_view to_string(IndicatorMode m) { return m == IndicatorMode::command ? "command" : "stream"; }

std::optional<IndicatorMode> indicator_mode_from_string(std::string_view s) {
  if (s == "stream") return IndicatorMode::stream;
  if (s == "command") return IndicatorMode::command;
  return std::nullopt;
}

std::string_view command_code(IndicatorCommand c) {
  switch (c) {
    case IndicatorCommand::request_weight: return "RW";
    case IndicatorCommand::zero: return "MZ";
    case IndicatorCommand::tare: return "MT";
  }
  return "RW";
}

common::Result<std::string> encode_command(int device_id, IndicatorCommand c) {
  // "ASCII device id dd": two decimal digits, so 00..99.
  if (device_id < 0 || device_id > 99)
    return make_error(errc::bad_argument, "CI-600A device id " + std::to_string(device_id) +
                                              " cannot be sent as two ASCII digits (0..99)");
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02d", device_id);
  return std::string(buf) + std::string(command_code(c)) + "\r\n";
}

bool reply_prefix_ok(Bytes b) {
  if (b.empty()) return true;
  if (b[0] == '!' || b[0] == '?') {  // "!\r\n" / "?\r\n"
    if (b.size() > 3) return false;
    if (b.size() > 1 && b[1] != CR) return false;
    if (b.size() > 2 && b[2] != LF) return false;
    return true;
  }
  // Echo "dd<CMD>\r\n": 0-1 ASCII digits, 2-3 command letters, 4 CR, 5 LF.
  if (b.size() > 6) return false;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const std::uint8_t c = b[i];
    const bool ok = i < 2 ? digit(c) : i < 4 ? upper(c) : i == 4 ? c == CR : c == LF;
    if (!ok) return false;
  }
  return true;
}

bool reply_valid(Bytes b) {
  if (b.size() == 3) return (b[0] == '!' || b[0] == '?') && reply_prefix_ok(b);
  return b.size() == 6 && digit(b[0]) && reply_prefix_ok(b);
}

std::optional<CommandReply> reply_parse(Bytes b) {
  if (!reply_valid(b)) return std::nullopt;
  CommandReply r;
  if (b[0] == '!') {
    r.kind = ReplyKind::cannot_execute;
  } else if (b[0] == '?') {
    r.kind = ReplyKind::unknown_command;
  } else {
    r.kind = ReplyKind::echo;
    r.device_id = (b[0] - '0') * 10 + (b[1] - '0');
    r.command = std::string{static_cast<char>(b[2]), static_cast<char>(b[3])};
  }
  return r;
}

}  // namespace rig::daq
