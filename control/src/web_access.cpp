#include "rig/control/web_access.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

namespace rig::control {

namespace {
// A short token is guessable from a lab network: 16 characters at least.
constexpr std::size_t kMinTokenChars = 16;
std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// "[::1]:8080" -> "::1", "Name:8080" -> "name", "127.0.0.1" -> "127.0.0.1"; "" if malformed.
std::string host_without_port(std::string_view h) {
  if (h.starts_with('[')) {
    const auto close = h.find(']');
    if (close == std::string_view::npos) return {};
    const auto rest = h.substr(close + 1);
    if (!rest.empty() && !rest.starts_with(':')) return {};
    return lower(h.substr(1, close - 1));
  }
  const auto colon = h.find(':');
  if (colon != std::string_view::npos && h.find(':', colon + 1) != std::string_view::npos) return {};  // bare IPv6
  std::string host = lower(h.substr(0, colon));
  if (host.ends_with('.')) host.pop_back();  // "localhost." is localhost
  return host;
}

bool is_ip_literal(const std::string& h) {
  if (h.find(':') != std::string::npos) return std::all_of(h.begin(), h.end(), [](char c) {
    return std::isxdigit(static_cast<unsigned char>(c)) || c == ':' || c == '.';
  });
  int dots = 0;
  for (char c : h) {
    if (c == '.') ++dots;
    else if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return dots == 3;
}
}  // namespace

bool host_allowed(std::string_view host_header, std::string_view listen_host,
                  const std::vector<std::string>& allowed_names) {
  const std::string host = host_without_port(host_header);
  if (host.empty()) return false;
  if (host == "localhost") return true;
  std::string listen = lower(listen_host);
  if (listen.size() >= 2 && listen.front() == '[' && listen.back() == ']') listen = listen.substr(1, listen.size() - 2);
  if (is_ip_literal(host)) return host == listen || listen == "0.0.0.0" || listen == "::";
  return std::any_of(allowed_names.begin(), allowed_names.end(), [&](const std::string& n) { return lower(n) == host; });
}

bool is_host_name(std::string_view s) {
  if (s.empty() || s.size() > 253 || s.front() == '-' || s.front() == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-';
  });
}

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

}  // namespace rig::control
