#include "web_access.hpp"

#include <sstream>
#include <stdexcept>

namespace rig::rigd {

namespace {
// A short token is guessable from a lab network: 16 characters at least.
constexpr std::size_t kMinTokenChars = 16;
}  // namespace

bool is_user_name(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '@' || c == '-'))
      return false;
  return true;
}

bool is_header_name(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
          std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos))
      return false;
  return true;
}

std::vector<ControlToken> parse_token_lines(const std::string& text, const std::string& source) {
  std::vector<ControlToken> out;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.empty() || f[0][0] == '#') continue;
    const auto where = source + ":" + std::to_string(line_no) + ": ";
    if (f.size() > 2) throw std::runtime_error(where + "expected 'USER TOKEN' or 'TOKEN'");
    ControlToken t{f.size() == 2 ? f[0] : std::string(), f.back()};
    if (f.size() == 2 && !is_user_name(t.user))
      throw std::runtime_error(where + "user '" + t.user + "' is not 1-64 of [A-Za-z0-9._@-]");
    if (t.token.size() < kMinTokenChars) throw std::runtime_error(where + "a token has >= 16 characters");
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace rig::rigd
