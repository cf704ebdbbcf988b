#pragma once
// CI-600A "command type 1" (CI-605 manual, RS-232 chapter, menu 2207): the host sends
// "dd<CMD>\r\n" with `dd` the device ID as two ASCII digits; the indicator echoes
// "dd<CMD>\r\n" when done, "!\r\n" when it could not execute (e.g. zero while unstable),
// "?\r\n" for an unknown command, and answers RW with one data frame.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "rig/common/result.hpp"
#include "rig/daq/ci600_frame.hpp"

namespace rig::daq {

// Menu 2207: the indicator streams frames, or answers "command type 1" requests.
enum class IndicatorMode { stream, command };
std::string_view to_string(IndicatorMode m);                                  // "stream", "command"
std::optional<IndicatorMode> indicator_mode_from_string(std::string_view s);  // nullopt if neither

enum class IndicatorCommand {
  request_weight,  // "RW": send one data frame
  zero,            // "MZ"
  tare,            // "MT"
};
std::string_view command_code(IndicatorCommand c);  // "RW", "MZ", "MT"

// "ddRW\r\n" etc. Device IDs 0..99 (two ASCII digits); anything else -> bad_argument.
common::Result<std::string> encode_command(int device_id, IndicatorCommand c);

enum class ReplyKind {
  echo,             // "dd<CMD>\r\n": command accepted/executed
  cannot_execute,   // "!\r\n"
  unknown_command,  // "?\r\n"
};

struct CommandReply {
  ReplyKind kind = ReplyKind::echo;
  int device_id = -1;   // echo only
  std::string command;  // echo only: two upper-case letters, e.g. "MZ"
};

// Longest reply: "ddXX\r\n".
inline constexpr std::size_t kMaxReplyLength = 6;

// Pure grammar of the replies (data frames are parsed by ci600_frame.hpp).
bool reply_prefix_ok(Bytes b);
bool reply_valid(Bytes b);
std::optional<CommandReply> reply_parse(Bytes b);

}  // namespace rig::daq
