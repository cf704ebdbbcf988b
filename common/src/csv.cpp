#include "rig/common/csv.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rig::common {

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string csv_number(double v, int precision) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

std::string csv_text(std::string_view s) {
  if (!s.empty() && std::string_view("=+-@\t\r").find(s.front()) != std::string_view::npos)
    return "'" + std::string(s);
  return std::string(s);
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) os_ << ',';
    os_ << csv_field(fields[i]);
  }
  os_ << "\r\n";
}

std::vector<std::vector<std::string>> parse_csv(std::string_view text, std::vector<std::size_t>& record_lines) {
  std::vector<std::vector<std::string>> rows;
  record_lines.clear();
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  std::size_t line = 1, quote_line = 0, record_line = 1;
  auto end_record = [&] {
    if (any || !field.empty()) {
      row.push_back(std::move(field));
      rows.push_back(std::move(row));
      record_lines.push_back(record_line);
    }
    field.clear();
    row.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      quote_line = line;
      any = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (c == '\r' || c == '\n') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      ++line;
      end_record();
      record_line = line;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted) throw std::runtime_error("CSV: unterminated quote opened on line " + std::to_string(quote_line));
  end_record();
  return rows;
}

std::vector<std::vector<std::string>> parse_csv(std::string_view text) {
  std::vector<std::size_t> lines;
  return parse_csv(text, lines);
}

}  // namespace rig::common
