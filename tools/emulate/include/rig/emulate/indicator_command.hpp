#pragma once
// CI-600A command mode, type 1 (CI-605 manual, RS-232 chapter, menu 2207): the host sends `dd<CMD>\r\n`
// with dd the two-digit ASCII device id. RW = send one frame, MZ = zero, MT = tare.
// Zero and tare are echoed as `dd<CMD>\r\n`; `!\r\n` = could not execute (e.g. the
// weight is unstable); `?\r\n` = unknown command. Commands addressed to another device
// id get no answer (the line may be shared, RS-422/485).
#include <optional>
#include <string>
#include <string_view>

namespace rig::emulate {

enum class IndicatorCommandKind { read_weight, zero, tare, unknown, other_device };

struct IndicatorCommand {
  IndicatorCommandKind kind = IndicatorCommandKind::unknown;
  std::string text;  // the line without its terminator, for the echo
};

// Classifies one line (without CR LF; a trailing CR is tolerated).
IndicatorCommand parse_indicator_command(std::string_view line, int device_id);

inline constexpr std::string_view kReplyCannotExecute = "!\r\n";
inline constexpr std::string_view kReplyUnknown = "?\r\n";

// Splits a byte stream into command lines at LF (CR before it dropped). Lines longer
// than kMaxLine without a terminator are discarded and reported as one unknown command.
class LineSplitter {
 public:
  static constexpr std::size_t kMaxLine = 64;
  // Feeds bytes; returns the complete lines found (in order).
  template <class F>
  void feed(std::string_view bytes, F&& on_line) {
    for (char ch : bytes) {
      if (ch == '\n') {
        if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
        on_line(std::string_view(buf_));
        buf_.clear();
      } else if (buf_.size() >= kMaxLine) {
        buf_.clear();
        on_line(std::string_view("\x01overlong"));
      } else {
        buf_ += ch;
      }
    }
  }

 private:
  std::string buf_;
};

}  // namespace rig::emulate
