#include "rig/common/text.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>

namespace rig::common {

namespace {

// One UTF-8 sequence at s[i]: its code point and length, or nothing if s[i..] is not valid
// UTF-8 (overlong forms, surrogates and code points above U+10FFFF included).
struct Decoded {
  char32_t cp = 0;
  std::size_t len = 0;
};
std::optional<Decoded> decode(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) return Decoded{c, 1};
  std::size_t len = 0;
  char32_t cp = 0, min = 0;
  if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F, min = 0x80;
  else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F, min = 0x800;
  else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07, min = 0x10000;
  else return std::nullopt;
  if (i + len > s.size()) return std::nullopt;
  for (std::size_t k = 1; k < len; ++k) {
    if ((b(k) & 0xC0) != 0x80) return std::nullopt;
    cp = (cp << 6) | (b(k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return std::nullopt;
  return Decoded{cp, len};
}

bool is_control(char32_t cp) {
  return cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp <= 0x9F)  // C0, DEL, C1
         || cp == 0x2028 || cp == 0x2029                        // line and paragraph separators
         || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);  // bidi embeddings, isolates
}

std::string name_of(char32_t cp) {
  static const char* const c0[] = {"NUL", "SOH", "STX", "ETX", "EOT", "ENQ", "ACK", "BEL", "BS", "TAB", "LF",
                                   "VT",  "FF",  "CR",  "SO",  "SI",  "DLE", "DC1", "DC2", "DC3", "DC4", "NAK",
                                   "SYN", "ETB", "CAN", "EM",  "SUB", "ESC", "FS",  "GS",  "RS",  "US"};
  char buf[32];
  if (cp < 0x20) std::snprintf(buf, sizeof buf, "%s (0x%02x)", c0[cp], static_cast<unsigned>(cp));
  else if (cp == 0x7F) std::snprintf(buf, sizeof buf, "DEL (0x7f)");
  else std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(cp));
  return buf;
}

}  // namespace

std::optional<std::string> text_problem(std::string_view text, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto d = decode(text, i);
    ++chars;
    if (!d) return "not valid UTF-8 (at character " + std::to_string(chars) + ")";
    if (is_control(d->cp))
      return "contains the control character " + name_of(d->cp) + " at character " + std::to_string(chars) +
             ": one line of printable text only";
    i += d->len;
  }
  if (chars > max_chars)
    return std::to_string(chars) + " characters: at most " + std::to_string(max_chars);
  return std::nullopt;
}

TextError::TextError(std::string field, std::string problem)
    : std::invalid_argument(field + ": " + problem), field_(std::move(field)), problem_(std::move(problem)) {}

void check_text(std::string_view field, std::string_view text, std::size_t max_chars) {
  if (auto p = text_problem(text, max_chars)) throw TextError(std::string(field), *p);
}

std::string escape_controls(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  char buf[16];
  for (std::size_t i = 0; i < text.size();) {
    const auto d = decode(text, i);
    if (!d) {
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(text[i]));
      out += buf;
      ++i;
      continue;
    }
    const char32_t cp = d->cp;
    if (cp == '\n') out += "\\n";
    else if (cp == '\r') out += "\\r";
    else if (cp == '\t') out += "\\t";
    else if (cp == 0x1B) out += "\\e";
    else if (is_control(cp)) {
      std::snprintf(buf, sizeof buf, cp < 0x100 ? "\\x%02x" : "\\u%04x", static_cast<unsigned>(cp));
      out += buf;
    } else {
      out.append(text.substr(i, d->len));
    }
    i += d->len;
  }
  return out;
}

std::string shortest_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace rig::common
