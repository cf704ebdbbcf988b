#include "probe_config_text.hpp"

#include <cstdio>
#include <optional>
#include <sstream>

namespace rig::cli {

namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// "[name]" or "[name] # comment" -> name; "[[x]]" and non-headers -> nullopt.
std::optional<std::string> header_name(const std::string& line) {
  std::string t = trim(line);
  if (t.size() < 3 || t[0] != '[' || t[1] == '[') return std::nullopt;
  const auto close = t.find(']');
  if (close == std::string::npos) return std::nullopt;
  return trim(t.substr(1, close - 1));
}

// The key of a "key = value" line, or nullopt (a comment, a blank, a header).
std::optional<std::string> key_of(const std::string& line) {
  const std::string t = trim(line);
  if (t.empty() || t[0] == '#' || t[0] == '[') return std::nullopt;
  const auto eq = t.find('=');
  if (eq == std::string::npos) return std::nullopt;
  return trim(t.substr(0, eq));
}

// The column of the comment after the value of a "key = value # comment" line, if any:
// after a quoted string's closing quote, or the first '#' of an unquoted value.
std::optional<std::size_t> comment_column(const std::string& line) {
  const auto eq = line.find('=');
  std::size_t i = line.find_first_not_of(" \t", eq + 1);
  if (i == std::string::npos) return std::nullopt;
  if (line[i] == '"' || line[i] == '\'') {
    const char q = line[i];
    for (++i; i < line.size() && line[i] != q; ++i)
      if (q == '"' && line[i] == '\\') ++i;
    ++i;
  }
  const auto hash = line.find('#', std::min(i, line.size()));
  if (hash == std::string::npos) return std::nullopt;
  return hash;
}

// "key = value", with the old line's comment kept in its column (or one space after).
std::string replaced_line(const std::string& old_line, const std::string& key, const std::string& value) {
  std::string line = key + " = " + value;
  const auto col = comment_column(old_line);
  if (!col) return line;
  line.resize(std::max(line.size() + 1, *col), ' ');
  return line + old_line.substr(*col);
}

std::string join(const std::vector<std::string>& lines, bool final_newline) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    out += lines[i];
    if (i + 1 < lines.size() || final_newline) out += '\n';
  }
  return out;
}

}  // namespace

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      out += b;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string render_section(const std::string& name, const TomlKeys& keys) {
  std::string out = "[" + name + "]\n";
  for (const auto& [k, v] : keys) out += k + " = " + v + "\n";
  return out;
}

std::string splice_section(const std::string& text, const std::string& name, const TomlKeys& keys) {
  std::vector<std::string> lines = split_lines(text);
  const bool final_newline = text.empty() || text.back() == '\n';
  std::size_t begin = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (header_name(lines[i]) == name) {
      begin = i;
      break;
    }
  if (begin == lines.size()) {  // no such section: append it
    std::string out = join(lines, true);
    if (!lines.empty() && !trim(lines.back()).empty()) out += "\n";
    return out + render_section(name, keys);
  }
  std::size_t end = begin + 1;
  while (end < lines.size() && !header_name(lines[end]) && trim(lines[end]).rfind("[[", 0) != 0) ++end;
  std::size_t last_key = begin;
  std::vector<std::string> missing;
  for (const auto& [k, v] : keys) {
    bool found = false;
    for (std::size_t i = begin + 1; i < end; ++i) {
      if (key_of(lines[i]) != k) continue;
      lines[i] = replaced_line(lines[i], k, v);
      found = true;
    }
    if (!found) missing.push_back(k + " = " + v);
  }
  for (std::size_t i = begin + 1; i < end; ++i)
    if (key_of(lines[i])) last_key = i;
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(last_key + 1), missing.begin(), missing.end());
  return join(lines, final_newline);
}

}  // namespace rig::cli
