#pragma once
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace rig::common {

// RFC 4180: fields containing comma, quote, CR or LF are quoted, quotes doubled,
// records end in CRLF.
std::string csv_field(std::string_view s);
std::string csv_number(double v, int precision = 6);
// A text field for a spreadsheet (OWASP "CSV injection"): text starting with = + - @ TAB or
// CR would be run as a formula by Excel/LibreOffice, so it gets a leading single quote.
// For text fields only (labels, notes, names): numbers go through csv_number unchanged,
// so a negative force stays a number.
std::string csv_text(std::string_view s);

class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& os) : os_(os) {}
  void row(const std::vector<std::string>& fields);
  void row(std::initializer_list<std::string> fields) { row(std::vector<std::string>(fields)); }

 private:
  std::ostream& os_;
};

// Parses RFC 4180 text (CRLF or LF records, quoted fields). Throws std::runtime_error
// with the line number on an unterminated quote.
std::vector<std::vector<std::string>> parse_csv(std::string_view text);
// The same, with the line each record starts on (1-based; blank lines are skipped, a
// quoted field may span lines) in record_lines, for errors that name the file's line.
std::vector<std::vector<std::string>> parse_csv(std::string_view text, std::vector<std::size_t>& record_lines);

}  // namespace rig::common
