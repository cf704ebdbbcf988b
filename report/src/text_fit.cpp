#include "rig/report/text_fit.hpp"

#include <algorithm>
#include <cstring>

namespace rig::report {
namespace {

// Advance widths in em, the larger of DejaVu Sans Book and Helvetica (DejaVu's are the
// larger almost everywhere: 'i' 0.278, digits 0.636, 'o' 0.612, 'H' 0.752, 'm' 0.974,
// 'W' 0.989), rounded up per class.
double em_width(char32_t c) {
  if (c == ' ' || std::strchr("ijlft.,:;'!|()[]", static_cast<int>(c < 128 ? c : 0)) != nullptr) return 0.40;
  if (c >= '0' && c <= '9') return 0.64;
  if (c == 'm' || c == 'w' || c == 'M' || c == 'W' || c == '@' || c == '%') return 1.0;
  if (c >= 'a' && c <= 'z') return 0.64;
  if (c >= 'A' && c <= 'Z') return 0.80;
  if (c < 128) return 0.84;  // punctuation and symbols: = + - _ / < > ...
  return 1.0;                // ², ±, –, accented letters: counted as wide
}

// UTF-8 to code points (a malformed byte counts as one wide character).
std::u32string decode(std::string_view s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 1;
    char32_t c = len == 1 ? b : b & (0xFF >> (len + 1));
    for (int k = 1; k < len && i + k < s.size(); ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(len == 1 && b >= 0x80 ? 0xFFFD : c);
    i += static_cast<std::size_t>(len);
  }
  return out;
}

// Byte length of the first `n` code points of s.
std::size_t prefix_bytes(std::string_view s, std::size_t n) {
  std::size_t i = 0;
  for (std::size_t k = 0; k < n && i < s.size(); ++k) {
    const auto b = static_cast<unsigned char>(s[i]);
    i += b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 1;
  }
  return std::min(i, s.size());
}

std::vector<std::string> words_of(const std::string& s) {
  std::vector<std::string> w;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto j = s.find(' ', i);
    const auto e = j == std::string::npos ? s.size() : j;
    if (e > i) w.push_back(s.substr(i, e - i));
    i = e + 1;
  }
  return w;
}

// A word wider than the line: cut into the longest pieces that fit.
void break_word(std::string word, double max_w, double font_px, bool bold, std::vector<std::string>& lines) {
  while (!word.empty()) {
    std::size_t n = decode(word).size();
    while (n > 1 && text_width_px(word.substr(0, prefix_bytes(word, n)), font_px, bold) > max_w) --n;
    const auto bytes = prefix_bytes(word, n);
    lines.push_back(word.substr(0, bytes));
    word.erase(0, bytes);
  }
}

}  // namespace

double text_width_px(std::string_view text, double font_px, bool bold) {
  double em = 0;
  for (char32_t c : decode(text)) em += em_width(c);
  return em * font_px * (bold ? 1.15 : 1.0);
}

FittedText fit_text(const std::string& text, double max_width_px, double font_px, double min_font_px, bool bold) {
  FittedText f;
  for (double size = font_px; size >= min_font_px - 1e-9; size -= 0.5)
    if (text_width_px(text, size, bold) <= max_width_px) return {size, {text}};
  f.font_px = min_font_px;
  std::string line;
  for (const auto& w : words_of(text)) {
    const std::string candidate = line.empty() ? w : line + " " + w;
    if (text_width_px(candidate, min_font_px, bold) <= max_width_px) {
      line = candidate;
      continue;
    }
    if (!line.empty()) f.lines.push_back(line);
    line.clear();
    if (text_width_px(w, min_font_px, bold) <= max_width_px) line = w;
    else break_word(w, max_width_px, min_font_px, bold, f.lines);
  }
  if (!line.empty() || f.lines.empty()) f.lines.push_back(line);
  return f;
}

}  // namespace rig::report
