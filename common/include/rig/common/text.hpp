#pragma once
// Text typed by people (an operator's name, a specimen label, a reason) is printed later on
// a technician's terminal, in tables and in CSV files. A control character in it (ESC, CR,
// LF, ...) would let a stored record move the cursor, clear the screen or forge a line of
// `rig show`, so such text is refused when it comes in (check_text) and, for records stored
// before that, escaped when it goes out (escape_controls).
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rig::common {

// The limits of the free-text fields, in characters (UTF-8 code points): long enough for
// what a lab writes there, short enough for one line of a table or of the audit log.
inline constexpr std::size_t kMaxNameChars = 100;    // operator, specimen label, method name
inline constexpr std::size_t kMaxReasonChars = 200;  // abort, exclusion and inclusion reasons
inline constexpr std::size_t kMaxNotesChars = 1000;  // specimen notes, method description

// Why `text` is not printable single-line text of at most max_chars characters, or nothing
// if it is: invalid UTF-8; a control character (C0 including TAB, CR and LF, DEL, C1, the
// Unicode line and paragraph separators and the bidirectional overrides that reorder what
// a terminal shows), named with its position ("ESC (0x1b) at character 5"); too long.
std::optional<std::string> text_problem(std::string_view text, std::size_t max_chars);

// A field that fails text_problem: what() is "<field>: <problem>".
class TextError : public std::invalid_argument {
 public:
  TextError(std::string field, std::string problem);
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_, problem_;
};

// Throws TextError naming `field` when text_problem finds something.
void check_text(std::string_view field, std::string_view text, std::size_t max_chars);

// `text` with every character text_problem calls a control character written as a visible
// escape ("\n", "\r", "\t", "\e", else "\xNN" or "\u202e") and each byte of invalid UTF-8
// as "\xNN": safe to print on a terminal, one line. Other text is unchanged.
std::string escape_controls(std::string_view text);

// The shortest text that reads back as the same double: "1e+308", "-1000", "0.2", not
// std::to_string's 309 digits or "-1000.000000". For messages and method files.
std::string shortest_number(double v);

}  // namespace rig::common
