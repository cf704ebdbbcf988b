#pragma once
// Who may start and abort from the browser view, and as whom (rigd's web_routes.cpp decides per
// request): named control tokens from [web] control_tokens or token_file, and, on the Unix
// socket behind a reverse proxy, the user the proxy names in a configured header. Pure:
// config.cpp and the tests use it without a daemon.
#include <string>
#include <string_view>
#include <vector>

namespace rig::control {

// The operator stored with a start when nobody is named: a plain token, or the Unix
// socket without [web] proxy_user_header.
inline constexpr std::string_view kUnnamedWebUser = "web";

struct ControlToken {
  std::string user;   // "" = a plain token (the start's own operator field, else "web")
  std::string token;  // >= 16 characters
};

struct WebAccess {
  std::vector<ControlToken> control_tokens;
  std::string proxy_user_header;  // e.g. "X-Remote-User"; read only on the Unix socket; "" = none
  std::vector<std::string> allowed_hosts;  // [web] allowed_hosts: more names a TCP request's Host may be
  bool view_needs_token = false;           // [web] view_needs_token: viewing needs a token too
};

// The DNS-rebinding check (a page on evil.example whose name its owner then points at
// 127.0.0.1 reaches the listener with "Host: evil.example"). A request on the TCP listener
// is served when its Host header, without the port, is "localhost", the IP address the
// listener is bound to (any IP address when it listens on every address, 0.0.0.0 or ::),
// or one of allowed_names (case-insensitive); an empty Host is not. listen_host: the
// address part of [web] listen ("127.0.0.1", "::").
bool host_allowed(std::string_view host_header, std::string_view listen_host,
                  const std::vector<std::string>& allowed_names);
// What [web] allowed_hosts may hold: a DNS name, 1..253 of [A-Za-z0-9.-], no port.
bool is_host_name(std::string_view s);

// 1..64 of [A-Za-z0-9._@-]: what a token's user, the proxy's header and the stored
// operator may be (no spaces or quotes: it goes into logs and the CSV metadata).
bool is_user_name(std::string_view s);
// An HTTP header name (RFC 9110 token characters), 1..64 long.
bool is_header_name(std::string_view s);

// A token file: one entry a line, "USER TOKEN" or a plain "TOKEN"; blank lines and lines
// starting with '#' skipped. Throws std::runtime_error("SOURCE:LINE: ...") on a bad line.
std::vector<ControlToken> parse_token_lines(const std::string& text, const std::string& source);

}  // namespace rig::control
