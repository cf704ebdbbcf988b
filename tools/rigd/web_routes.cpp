#include "web_routes.hpp"

#include <nlohmann/json.hpp>

#include "json_line.hpp"

namespace rig::rigd {

using json = nlohmann::json;

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

WebReply json_reply(int status, const std::string& body) { return {status, "application/json", body, {}}; }
WebReply error_reply(int status, const std::string& why) { return json_reply(status, refusal(why)); }

// Equal length and content, in time independent of where they differ (a token).
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  std::int64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

// "/api/trials/12/csv" -> {"api", "trials", "12", "csv"}
std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::size_t i = 1;
  while (i <= path.size()) {
    const std::size_t j = path.find('/', i);
    const std::size_t end = j == std::string::npos ? path.size() : j;
    if (end > i) out.push_back(path.substr(i, end - i));
    i = end + 1;
  }
  return out;
}

WebReply control(const WebRequest& r, const WebApi& api, const control::WebAccess& access, const std::string& what) {
  if (r.method != "POST") return error_reply(405, what + " takes POST");
  const auto grant = control_grant(r, access);
  if (!grant.allowed) return error_reply(403, grant.refusal);
  json body;
  try {
    body = r.body.empty() ? json::object() : json::parse(r.body);
  } catch (const std::exception&) {
    return error_reply(400, "the body is not JSON");
  }
  if (!body.is_object()) return error_reply(400, "the body must be a JSON object");
  std::string reply;
  if (what == "start") {
    const auto spec = body.find("specimen_id");
    const auto method = body.find("method");
    if (spec == body.end() || !spec->is_number_integer() || method == body.end() || !method->is_string())
      return error_reply(400, "start needs {\"specimen_id\": N, \"method\": \"NAME\"}");
    const auto op = body.find("operator");
    const bool has_op = op != body.end() && op->is_string();
    if (grant.named && has_op && op->get<std::string>() != grant.user)
      return error_reply(403, "operator '" + op->get<std::string>() + "' is not " + grant.user +
                                  ", whom this token (or the proxy) names: a start is stored as that user");
    reply = api.start(spec->get<std::int64_t>(), method->get<std::string>(),
                      grant.named || !has_op ? grant.user : op->get<std::string>(), grant.caller());
  } else {
    const auto reason = body.find("reason");
    reply = api.abort(reason != body.end() && reason->is_string() ? reason->get<std::string>() : "aborted from the web page",
                      grant.caller());
  }
  // The control socket's reply, as is: {"ok":false,...} (refused while running, an
  // instrument missing) is a 409 so the page shows the reason.
  const bool ok = reply.find("\"ok\":true") != std::string::npos;
  return json_reply(ok ? 200 : 409, reply);
}

WebReply trial_routes(const std::vector<std::string>& seg, const Target& t, const WebApi& api) {
  if (seg.size() == 2) return json_reply(200, api.trials(t.query));
  const auto id = parse_id(seg[2]);
  if (!id || seg.size() > 4) return error_reply(404, "no such trial");
  if (seg.size() == 3) {
    auto doc = api.trial(*id);
    return doc ? json_reply(200, *doc) : error_reply(404, "no such trial");
  }
  static const std::map<std::string, std::pair<std::string, std::string>> kinds{
      {"csv", {"text/csv", ".csv"}}, {"meta.csv", {"text/csv", ".meta.csv"}}, {"svg", {"image/svg+xml", ".svg"}}};
  const auto k = kinds.find(seg[3]);
  if (k == kinds.end()) return error_reply(404, "downloads: csv, meta.csv, svg");
  auto body = api.download(*id, seg[3]);
  if (!body) return error_reply(404, "no such trial");
  return {200, k->second.first, std::move(*body),
          "attachment; filename=\"trial-" + std::to_string(*id) + k->second.second + "\""};
}

}  // namespace

std::optional<std::string> percent_decode(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '+') c = ' ';
    else if (c == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hex_digit(s[i + 1]), lo = hex_digit(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return std::nullopt;
    out.push_back(c);
  }
  return out;
}

std::optional<Target> parse_target(const std::string& target) {
  if (target.empty() || target[0] != '/') return std::nullopt;
  Target t;
  const std::size_t q = target.find('?');
  auto path = percent_decode(target.substr(0, q));
  if (!path) return std::nullopt;
  t.path = *path;
  if (q == std::string::npos) return t;
  const std::string query = target.substr(q + 1);
  std::size_t i = 0;
  while (i <= query.size()) {
    const std::size_t amp = std::min(query.find('&', i), query.size());
    const std::string pair = query.substr(i, amp - i);
    if (!pair.empty()) {
      const std::size_t eq = pair.find('=');
      auto k = percent_decode(pair.substr(0, eq));
      auto v = percent_decode(eq == std::string::npos ? "" : pair.substr(eq + 1));
      if (!k || !v) return std::nullopt;
      t.query[*k] = *v;
    }
    i = amp + 1;
  }
  return t;
}

std::optional<std::string> static_relative_path(const std::string& path) {
  if (path == "/") return std::string("index.html");
  if (path.size() < 2 || path[0] != '/' || path.size() > 200) return std::nullopt;
  const std::string rel = path.substr(1);
  // ".." anywhere, not only as a segment: no page has it, and a check that needs no
  // segment logic is the one a reviewer (and the fuzz target's invariant) can trust.
  if (rel.find("..") != std::string::npos) return std::nullopt;
  bool segment_start = true;
  for (std::size_t i = 0; i < rel.size(); ++i) {
    const char c = rel[i];
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                       c == '_' || c == '.';
    if (c == '/') {
      if (segment_start) return std::nullopt;  // "//" or a leading '/'
      segment_start = true;
      continue;
    }
    if (!plain || (segment_start && c == '.')) return std::nullopt;  // ".hidden"
    segment_start = false;
  }
  if (segment_start) return std::nullopt;  // a trailing '/'
  return rel;
}

std::string content_type_for(const std::string& file) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  return "application/octet-stream";
}

ControlGrant control_grant(const WebRequest& r, const control::WebAccess& access) {
  const std::string& header = access.proxy_user_header;
  if (r.via_unix_socket && !header.empty()) {  // the reverse proxy in front logs users in
    if (control::is_user_name(r.proxy_user)) return {true, true, r.proxy_user, {}};
    return {false, false, {}, r.proxy_user.empty() ? "control through the Unix socket needs the proxy's " + header + " header"
                                                   : "the proxy's " + header + " is not a user name"};
  }
  const control::ControlToken* match = nullptr;
  if (!r.token.empty())
    for (const auto& t : access.control_tokens)  // every token compared: the time does not say which matched
      if (same_secret(t.token, r.token) && !match) match = &t;
  if (match && !match->user.empty()) return {true, true, match->user, {}};
  if (match || r.via_unix_socket) return {true, false, std::string(control::kUnnamedWebUser), {}};
  return {false, false, {},
          "control needs a token: send 'Authorization: Bearer TOKEN' with a token from [web] control_tokens or "
          "token_file, or come through the Unix socket [web] unix"};
}

bool may_view(const WebRequest& r, const control::WebAccess& access) {
  return !access.view_needs_token || control_grant(r, access).allowed;
}

WebReply route(const WebRequest& request, const WebApi& api, const control::WebAccess& access) {
  const auto t = parse_target(request.target);
  if (!t) return error_reply(400, "malformed request target");
  WebRequest r = request;
  if (const auto q = t->query.find("token"); r.token.empty() && q != t->query.end()) r.token = q->second;
  const auto seg = segments(t->path);
  if (!seg.empty() && seg[0] == "api") {
    if (seg.size() == 2 && (seg[1] == "start" || seg[1] == "abort")) return control(r, api, access, seg[1]);
    if (r.method != "GET" && r.method != "HEAD") return error_reply(405, "the API takes GET (start and abort: POST)");
    // Whether this browser may control: asked by the page before it has shown any data.
    if (!(seg.size() == 2 && seg[1] == "access") && !may_view(r, access)) return error_reply(403, kViewNeedsToken);
    if (seg.size() == 2 && seg[1] == "status") return json_reply(200, api.status());
    if (seg.size() == 2 && seg[1] == "catalogue") return json_reply(200, api.specimens_and_methods());
    if (seg.size() == 2 && seg[1] == "calibration") return json_reply(200, api.calibration());
    if (seg.size() == 2 && seg[1] == "access") {
      const auto g = control_grant(r, access);
      return json_reply(200, json_line({{"ok", true}, {"control", g.allowed}, {"user", g.named ? json(g.user) : json()}}));
    }
    if (seg.size() >= 2 && seg[1] == "trials") return trial_routes(seg, *t, api);
    return error_reply(404, "no such API route");
  }
  if (r.method != "GET" && r.method != "HEAD") return error_reply(405, "pages take GET");
  const auto rel = static_relative_path(t->path);
  if (!rel) return error_reply(404, "not found");
  auto body = api.static_file(*rel);
  if (!body) return error_reply(404, "not found");
  return {200, content_type_for(*rel), std::move(*body), {}};
}

}  // namespace rig::rigd
