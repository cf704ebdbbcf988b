#pragma once
// CLI11 checks for the values a technician types: free text that is stored and printed
// later, and numbers that must be written in decimal. A refused value is a usage error
// (exit 2) naming the flag, before anything is stored.
#include <CLI/CLI.hpp>
#include <regex>
#include <string>

#include "rig/common/text.hpp"

namespace rig::cli {

// One line of printable text of at most max_chars characters (rig::common::text_problem):
// a name, a reason, a label stored and printed on terminals later.
inline CLI::Validator single_line_text(std::size_t max_chars) {
  return CLI::Validator(
      [max_chars](const std::string& v) { return rig::common::text_problem(v, max_chars).value_or(std::string()); },
      "", "single_line_text");
}

// CLI11 reads a double with std::strtold, which also takes "0x14" (as 20), "inf", "nan"
// and leading blanks: a slip of the keyboard would be stored as a plausible number. Only
// a decimal number is accepted: an optional sign, digits with an optional point, an
// optional exponent ("20", "-1.5", "3e2").
inline CLI::Validator decimal_number() {
  return CLI::Validator(
      [](const std::string& v) {
        static const std::regex k(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
        return std::regex_match(v, k) ? std::string()
                                      : "'" + rig::common::escape_controls(v) + "' is not a decimal number";
      },
      "", "decimal_number");
}

}  // namespace rig::cli
