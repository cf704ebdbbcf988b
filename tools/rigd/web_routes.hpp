#pragma once
// The browser view's routing: a request (method, target, body, who sent it) to a reply,
// with no I/O (web_server.cpp reads and writes the sockets; WebApi reaches the daemon).
// Pure so that tests and the fuzzer (tests/fuzz/fuzz_web_routes.cpp) drive it directly.
// Viewing (status, trials, downloads, the live stream) is open to whoever can reach the
// listener (127.0.0.1 by default: every local user) unless [web] view_needs_token is set:
// then it needs what control needs (may_view), else 403; the pages themselves stay open
// (they hold no data). Start and abort need a control token from [web] or the Unix socket
// behind a reverse proxy, else 403 with the reason (web_access.hpp: as whom). A token
// comes in 'Authorization: Bearer TOKEN', X-Rig-Token, or (for links and the WebSocket,
// which a browser cannot give headers) a ?token= query parameter.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rig/control/web_access.hpp"

namespace rig::rigd {

struct WebRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // "/api/trials?texture=loam"
  std::string body;
  std::string token;   // Authorization: Bearer TOKEN, or the X-Rig-Token header
  bool via_unix_socket = false;
  // The value of [web] proxy_user_header; web_server.cpp reads it on the Unix socket only.
  std::string proxy_user;
};

struct WebReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::string disposition;  // Content-Disposition for a download, else empty
};

// What the routes need from the daemon; each returns a JSON document (or CSV/SVG text).
struct WebApi {
  std::function<std::string()> status;
  // caller: who asked, as the record names them (ControlGrant::caller).
  std::function<std::string(std::int64_t specimen, const std::string& method, const std::string& operator_name,
                            const std::string& caller)> start;
  std::function<std::string(const std::string& reason, const std::string& caller)> abort;
  std::function<std::string()> specimens_and_methods;
  std::function<std::string(const std::map<std::string, std::string>& filters)> trials;
  std::function<std::optional<std::string>(std::int64_t id)> trial;  // none: no such trial
  // kind: "csv", "meta.csv", "svg"
  std::function<std::optional<std::string>(std::int64_t id, const std::string& kind)> download;
  std::function<std::string()> calibration;
  std::function<std::optional<std::string>(const std::string& relative_path)> static_file;
};

// "/a/b?x=1&y=%20z" -> path "/a/b", query {x: "1", y: " z"}; nullopt if malformed (bad
// percent escape, NUL, not starting with '/').
struct Target {
  std::string path;
  std::map<std::string, std::string> query;
};
std::optional<Target> parse_target(const std::string& target);
std::optional<std::string> percent_decode(const std::string& s);

// A static file's path under the static dir, or nullopt: only [A-Za-z0-9._-/] segments,
// no "..", no leading dot, no empty segment ("/" -> "index.html").
std::optional<std::string> static_relative_path(const std::string& path);
std::string content_type_for(const std::string& file);

// Whether a request may start and abort, and the operator a start is stored as:
//  - on the Unix socket with [web] proxy_user_header set: the header's user (no header,
//    or not a user name: refused; the proxy in front logs users in and sets it);
//  - else a matching control token: its user (a plain token: unnamed);
//  - else the Unix socket (no header configured): unnamed;
//  - else refused: a token is needed. The header is never read on TCP.
// Unnamed, a start's operator is its body's "operator", else "web"; named, the body's
// operator must be absent or that user (another name is a 403).
struct ControlGrant {
  bool allowed = false;
  bool named = false;
  std::string user;     // named: the token's or the proxy's user; else "web"
  std::string refusal;  // why not, when !allowed
  // The caller a start or abort is stored as (the trial's and the audit log's caller_user;
  // no uid: over TCP the kernel names nobody): the user with the transport, "anna (web)";
  // unnamed, "web". The operator field stays what was typed.
  std::string caller() const { return named ? user + " (web)" : std::string(control::kUnnamedWebUser); }
};
ControlGrant control_grant(const WebRequest& r, const control::WebAccess& access);
// Whether the request may read data: always, or with view_needs_token what control_grant allows.
bool may_view(const WebRequest& r, const control::WebAccess& access);
inline constexpr const char* kViewNeedsToken =
    "viewing needs a token ([web] view_needs_token): send 'Authorization: Bearer TOKEN' or ?token=TOKEN with a "
    "token from [web] control_tokens or token_file, or come through the Unix socket [web] unix";
WebReply route(const WebRequest& r, const WebApi& api, const control::WebAccess& access);

}  // namespace rig::rigd
