// Fuzzes the browser view's request routing (tools/rigd/web_routes.cpp, rig::rigd::route)
// with an input split into method, target, token and body at the first three newlines.
// Invariants: a reply with a status in 200..599; start and abort reach the daemon only
// with a configured token (or the Unix socket); a start with anna's token is stored as
// anna; the proxy's user header counts only on the Unix socket; a static file is only asked for by a
// path without "..", dot segments, or characters outside [A-Za-z0-9._-/].
#include <string>

#include "fuzz_check.hpp"
#include "web_routes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::string part[4];
  std::size_t at = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t nl = i < 3 ? in.find('\n', at) : std::string::npos;
    part[i] = in.substr(std::min(at, in.size()), nl == std::string::npos ? std::string::npos : nl - at);
    at = nl == std::string::npos ? in.size() : nl + 1;
  }
  // A method starting with 'U' comes through the Unix socket; with 'P', with the proxy's
  // user header (set to the token part: whatever the fuzzer puts there).
  const bool via_unix = !part[0].empty() && part[0][0] == 'U';
  rig::rigd::WebRequest r{part[0], part[1], part[3], part[2], via_unix, part[0].find('P') != std::string::npos ? part[2] : ""};
  const bool with_header = part[0].find('H') != std::string::npos;  // proxy_user_header configured
  const rig::control::WebAccess access{{{"", "fuzz-token-0123456789"}, {"anna", "anna-token-0123456789"}},
                                    with_header ? "X-Remote-User" : ""};
  bool controlled = false;
  std::string started_by;
  rig::rigd::WebApi api;
  api.status = [] { return std::string("{}"); };
  api.start = [&](std::int64_t, const std::string&, const std::string& op, const std::string&) {
    controlled = true;
    started_by = op;
    return std::string(R"({"ok":true})");
  };
  api.abort = [&](const std::string&, const std::string&) {
    controlled = true;
    return std::string(R"({"ok":false})");
  };
  api.specimens_and_methods = api.calibration = api.status;
  api.trials = [](const std::map<std::string, std::string>&) { return std::string("{}"); };
  api.trial = [](std::int64_t) { return std::optional<std::string>("{}"); };
  api.download = [](std::int64_t, const std::string&) { return std::optional<std::string>("x"); };
  api.static_file = [](const std::string& rel) {
    FUZZ_CHECK(rel.find("..") == std::string::npos && rel[0] != '.' && rel.find("/.") == std::string::npos);
    for (char c : rel) FUZZ_CHECK(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '/');
    return std::optional<std::string>("page");
  };
  const auto reply = rig::rigd::route(r, api, access);
  FUZZ_CHECK(reply.status >= 200 && reply.status <= 599);
  if (controlled)
    FUZZ_CHECK(r.via_unix_socket || r.token == "fuzz-token-0123456789" || r.token == "anna-token-0123456789");
  const bool proxied = via_unix && with_header;
  if (!started_by.empty() && r.token == "anna-token-0123456789" && !proxied) FUZZ_CHECK(started_by == "anna");
  if (!started_by.empty() && proxied) FUZZ_CHECK(started_by == r.proxy_user && rig::control::is_user_name(started_by));
  return 0;
}
