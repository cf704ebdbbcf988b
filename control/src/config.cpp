#include "rig/control/config.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "rig/common/paths.hpp"
#include "rig/common/text.hpp"  // shortest_number
#include "rig/daq/indicator.hpp"  // kMaxReadHoldMs

namespace rig::control {

Config default_config() {
  Config c;
  const std::string home = common::default_home();
  c.database = home + "/soilrig.db";
  c.recovery_dir = home + "/recovery";
  c.socket = home + "/rigd.sock";
  c.indicator.port = home + "/dev/indicator";
  c.stand.port = home + "/dev/stand";
  return c;
}

namespace {

[[noreturn]] void fail(const std::string& src, const toml::node* n, const std::string& key, const std::string& why) {
  std::ostringstream os;
  os << src;
  if (n && n->source().begin.line) os << ":" << n->source().begin.line;
  os << ": key '" << key << "': " << why;
  throw std::runtime_error(os.str());
}

class Reader {
 public:
  Reader(const toml::table& root, std::string src) : root_(root), src_(std::move(src)) {}

  const toml::table* table(const std::string& name, const std::set<std::string>& keys) {
    const toml::node* n = root_.get(name);
    if (!n) return nullptr;
    const auto* t = n->as_table();
    if (!t) fail(src_, n, name, "must be a table [" + name + "]");
    for (auto&& [k, v] : *t)
      if (!keys.count(std::string(k.str())))
        fail(src_, &v, name + "." + std::string(k.str()), "unknown key (known: " + join(keys) + ")");
    return t;
  }
  void str(const toml::table* t, const std::string& sect, const char* key, std::string& out) {
    if (!t) return;
    if (const toml::node* n = t->get(key)) {
      auto v = n->value<std::string>();
      if (!v) fail(src_, n, sect + "." + key, "must be a string");
      out = *v;
    }
  }
  void integer(const toml::table* t, const std::string& sect, const char* key, int& out, long lo, long hi) {
    if (!t) return;
    if (const toml::node* n = t->get(key)) {
      // is_integer() first: toml++'s value<int64_t>() on a float node is a bare cast,
      // undefined behaviour for 4807E190 (fuzz_rigd_config, tests/fuzz/regressions).
      if (!n->is_integer()) fail(src_, n, sect + "." + key, "must be an integer");
      auto v = n->value<std::int64_t>();
      if (!v) fail(src_, n, sect + "." + key, "must be an integer");
      if (*v < lo || *v > hi)
        fail(src_, n, sect + "." + key, std::to_string(*v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      out = static_cast<int>(*v);
    }
  }
  void number(const toml::table* t, const std::string& sect, const char* key, double& out, double lo, double hi) {
    if (!t) return;
    if (const toml::node* n = t->get(key)) {
      auto v = n->value<double>();
      if (!v) fail(src_, n, sect + "." + key, "must be a number");
      // TOML has nan and inf literals; a NaN passes every comparison below (a NaN soft
      // limit would disable the limit), so a non-finite value is refused first.
      // Shortest round-trip numbers: "1e+308 is outside [-1000, 1000]", not 309 digits.
      using common::shortest_number;
      const std::string range = "[" + shortest_number(lo) + ", " + shortest_number(hi) + "]";
      if (!std::isfinite(*v)) fail(src_, n, sect + "." + key, "must be a finite number in " + range + " (not nan or inf)");
      if (*v < lo || *v > hi) fail(src_, n, sect + "." + key, shortest_number(*v) + " is outside " + range);
      out = *v;
    }
  }
  // An array of strings; `valid` says why an element is refused ("" = accepted).
  void strings(const toml::table* t, const std::string& sect, const char* key,
               std::optional<std::vector<std::string>>& out, std::string (*valid)(const std::string&)) {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const auto* a = n->as_array();
    if (!a) fail(src_, n, sect + "." + key, "must be an array of strings");
    out.emplace();
    for (const auto& e : *a) {
      auto v = e.value<std::string>();
      if (!v) fail(src_, &e, sect + "." + key, "must be an array of strings");
      if (const std::string why = valid(*v); !why.empty()) fail(src_, &e, sect + "." + key, why);
      out->push_back(*v);
    }
  }
  void oneof(const toml::table* t, const std::string& sect, const char* key, std::string& out,
             const std::set<std::string>& allowed) {
    str(t, sect, key, out);
    if (t && t->get(key) && !allowed.count(out))
      fail(src_, t->get(key), sect + "." + key, "'" + out + "' is not one of " + join(allowed));
  }
  // A string key whose text names an enumerator: `from_string` is the one parser of that
  // text (daq's), so rigd and the stored settings cannot disagree on the spelling.
  template <class E, class Parse>
  void enumerated(const toml::table* t, const std::string& sect, const char* key, E& out, Parse from_string,
                  const char* allowed) {
    std::string text;
    str(t, sect, key, text);
    if (!t || !t->get(key)) return;
    const auto v = from_string(text);
    if (!v) fail(src_, t->get(key), sect + "." + key, "'" + text + "' is not one of " + allowed);
    out = *v;
  }
  void port(const toml::table* t, const std::string& sect, PortConfig& p) {
    str(t, sect, "port", p.port);
    integer(t, sect, "baud", p.baud, 0, 115200);
    static const std::set<long> bauds{1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200};  // menu 2203
    if (t && t->get("baud") && !bauds.count(p.baud))
      fail(src_, t->get("baud"), sect + ".baud", std::to_string(p.baud) + " is not a CI-600A/ESM303 rate (1200..115200)");
    oneof(t, sect, "framing", p.framing, {"8N1", "7E1", "7O1", "7O2", "8E1", "8O1"});  // menu 2204
  }

  const std::string& src() const { return src_; }

 private:
  template <class C>
  static std::string join(const C& c) {
    std::string s;
    for (const auto& x : c) s += (s.empty() ? "" : ", ") + std::string(x);
    return s;
  }
  const toml::table& root_;
  std::string src_;
};

// [control] socket_mode: an octal string ("0660"), as chmod takes it.
void socket_mode(Reader& r, const toml::table* ct, int& out) {
  std::string mode;
  r.str(ct, "control", "socket_mode", mode);
  if (mode.empty()) return;
  try {
    std::size_t used = 0;
    out = std::stoi(mode, &used, 8);
    if (used != mode.size() || out < 0 || out > 0777) throw std::invalid_argument(mode);
  } catch (const std::exception&) {
    fail(r.src(), ct->get("socket_mode"), "control.socket_mode", "'" + mode + "' is not an octal mode like \"0660\"");
  }
}

// control_tokens: "TOKEN" (a plain token) or {user = "anna", token = "TOKEN"}.
ControlToken read_control_token(Reader& r, const toml::node& e) {
  const char* key = "web.control_tokens";
  ControlToken t;
  if (const auto* tt = e.as_table()) {
    for (const auto& [k, v] : *tt)
      if (k.str() != "user" && k.str() != "token") fail(r.src(), &v, key, "an entry has user and token only");
    t.user = (*tt)["user"].value<std::string>().value_or("");
    t.token = (*tt)["token"].value<std::string>().value_or("");
    if (!is_user_name(t.user)) fail(r.src(), &e, key, "user '" + t.user + "' is not 1-64 of [A-Za-z0-9._@-]");
  } else if (auto v = e.value<std::string>()) {
    t.token = *v;
  } else {
    fail(r.src(), &e, key, "each entry is a token string or {user = \"NAME\", token = \"TOKEN\"}");
  }
  // A short token is guessable from a lab network: 16 characters at least.
  if (t.token.size() < 16) fail(r.src(), &e, key, "each token must be a string of >= 16 characters");
  return t;
}

void read_web(Reader& r, WebConfig& w) {
  const auto* t = r.table("web", {"enabled", "listen", "unix", "static_dir", "control_tokens", "token_file",
                                  "proxy_user_header", "allowed_hosts", "view_needs_token"});
  if (!t) return;
  auto boolean = [&](const char* key, bool& out) {
    if (const toml::node* n = t->get(key)) {
      if (!n->is_boolean()) fail(r.src(), n, std::string("web.") + key, "must be true or false");
      out = n->value<bool>().value_or(false);
    }
  };
  boolean("enabled", w.enabled);
  boolean("view_needs_token", w.view_needs_token);
  std::optional<std::vector<std::string>> hosts;
  r.strings(t, "web", "allowed_hosts", hosts, [](const std::string& h) {
    return is_host_name(h) ? std::string()
                           : "'" + h + "' is not a host name (letters, digits, '.' and '-'; no port, no address)";
  });
  if (hosts) w.allowed_hosts = *hosts;
  r.str(t, "web", "listen", w.listen);
  r.str(t, "web", "unix", w.unix_socket);
  r.str(t, "web", "static_dir", w.static_dir);
  r.str(t, "web", "token_file", w.token_file);
  r.str(t, "web", "proxy_user_header", w.proxy_user_header);
  if (const toml::node* n = t->get("control_tokens")) {
    const auto* a = n->as_array();
    if (!a) fail(r.src(), n, "web.control_tokens", "must be an array");
    for (const auto& e : *a) w.control_tokens.push_back(read_control_token(r, e));
  }
  if (!w.listen.empty() && w.listen.rfind(':') == std::string::npos)
    fail(r.src(), t->get("listen"), "web.listen", "'" + w.listen + "' is not HOST:PORT");
  if (!w.proxy_user_header.empty() && !is_header_name(w.proxy_user_header))
    fail(r.src(), t->get("proxy_user_header"), "web.proxy_user_header", "'" + w.proxy_user_header + "' is not a header name");
}

// [campaign]: rig's executor defaults (campaign_config.hpp). Each key stays unset unless
// given, so the command line's own default applies.
void read_campaign(Reader& r, CampaignConfig& c) {
  const auto* t = r.table("campaign", {"executor", "campaign_root", "partition", "account", "time_limit_min",
                                       "max_array_size", "sbatch_options", "retries", "rig_binary"});
  if (!t) return;
  auto text = [&](const char* key, std::optional<std::string>& out) {
    if (!t->get(key)) return;
    std::string v;
    r.str(t, "campaign", key, v);
    out = v;
  };
  auto whole = [&](const char* key, std::optional<int>& out, long lo, long hi) {
    if (!t->get(key)) return;
    int v = 0;
    r.integer(t, "campaign", key, v, lo, hi);
    out = v;
  };
  if (t->get("executor")) {
    std::string v;
    r.oneof(t, "campaign", "executor", v, {"local", "slurm"});
    c.executor = v;
  }
  text("campaign_root", c.campaign_root);
  text("partition", c.partition);
  text("account", c.account);
  text("rig_binary", c.rig_binary);
  whole("time_limit_min", c.time_limit_min, 1, 525600);  // a year: sbatch --time in minutes
  whole("max_array_size", c.max_array_size, 1, 4000000);  // Slurm's MaxArraySize is at most 4000001
  whole("retries", c.retries, 0, 100);
  r.strings(t, "campaign", "sbatch_options", c.sbatch_options, [](const std::string& o) {
    return o.rfind('-', 0) == 0 ? std::string() : "'" + o + "' is not an sbatch option (like \"--qos=short\")";
  });
}

void refuse_unknown_sections(const toml::table& root, const std::string& src) {
  for (auto&& [k, v] : root) {
    static const std::set<std::string> sections{"storage", "control", "indicator", "stand",
                                                "safety",  "daemon",  "web",       "campaign"};
    if (!sections.count(std::string(k.str())))
      fail(src, &v, std::string(k.str()),
           "unknown section (known: storage, control, indicator, stand, safety, daemon, web, campaign)");
  }
}

}  // namespace

Config parse_config(const std::string& text, const std::string& src) {
  toml::table root;
  try {
    root = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << src << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw std::runtime_error(os.str());
  }
  Config c = default_config();
  c.source = src;
  Reader r(root, src);
  refuse_unknown_sections(root, src);
  const auto* st = r.table("storage", {"database", "recovery_dir", "commit_interval_ms", "commit_stall_ms"});
  r.str(st, "storage", "database", c.database);
  r.str(st, "storage", "recovery_dir", c.recovery_dir);
  r.integer(st, "storage", "commit_interval_ms", c.commit_interval_ms, 10, 250);
  r.integer(st, "storage", "commit_stall_ms", c.commit_stall_ms, 500, 60000);

  const auto* ct = r.table("control", {"socket", "socket_mode", "socket_group"});
  r.str(ct, "control", "socket", c.socket);
  socket_mode(r, ct, c.socket_mode);
  r.str(ct, "control", "socket_group", c.socket_group);

  const auto* it = r.table("indicator", {"port", "baud", "framing", "format", "mode", "device_id", "poll_interval_ms", "read_hold_ms"});
  r.port(it, "indicator", c.indicator);
  r.enumerated(it, "indicator", "format", c.indicator.format, daq::frame_format_from_string, "and18, cas10, cas22");
  r.enumerated(it, "indicator", "mode", c.indicator.mode, daq::indicator_mode_from_string, "command, stream");
  r.integer(it, "indicator", "device_id", c.indicator.device_id, 0, 99);
  r.integer(it, "indicator", "poll_interval_ms", c.indicator.poll_interval_ms, 1, 1000);
  r.integer(it, "indicator", "read_hold_ms", c.indicator.read_hold_ms, 0, daq::kMaxReadHoldMs);

  const auto* sd = r.table("stand", {"port", "baud", "framing", "protocol", "poll_interval_ms"});
  r.port(sd, "stand", c.stand);
  r.oneof(sd, "stand", "protocol", c.stand.protocol, {"esm303"});
  r.integer(sd, "stand", "poll_interval_ms", c.stand.poll_interval_ms, 5, 1000);

  const auto* sf = r.table("safety", {"soft_lower_mm", "soft_upper_mm", "indicator_timeout_ms", "stand_timeout_ms",
                                       "zero_preload_limit_n", "force_limit_n"});
  r.number(sf, "safety", "soft_lower_mm", c.safety.soft_lower_mm, -1000, 1000);
  r.number(sf, "safety", "soft_upper_mm", c.safety.soft_upper_mm, -1000, 1000);
  r.integer(sf, "safety", "indicator_timeout_ms", c.safety.indicator_timeout_ms, 50, 10000);
  r.integer(sf, "safety", "stand_timeout_ms", c.safety.stand_timeout_ms, 50, 10000);
  r.number(sf, "safety", "zero_preload_limit_n", c.safety.zero_preload_limit_n, 0, 981);
  r.number(sf, "safety", "force_limit_n", c.safety.force_limit_n, 1, common::kIndicatorCapacity_n);
  if (c.safety.soft_lower_mm >= c.safety.soft_upper_mm)
    fail(src, sf ? sf->get("soft_lower_mm") : nullptr, "safety.soft_lower_mm", "must be below safety.soft_upper_mm");

  const auto* dm = r.table("daemon", {"reconnect_interval_ms", "frame_rate_window_ms"});
  r.integer(dm, "daemon", "reconnect_interval_ms", c.reconnect_interval_ms, 50, 60000);
  r.integer(dm, "daemon", "frame_rate_window_ms", c.frame_rate_window_ms, 200, 10000);
  read_web(r, c.web);
  read_campaign(r, c.campaign);
  return c;
}

namespace {
// The address part of HOST:PORT, brackets off: "127.0.0.1", "::1".
std::string listen_host(const std::string& listen) {
  std::string h = listen.substr(0, listen.rfind(':'));
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  return h;
}
bool is_loopback(const std::string& host) { return host.rfind("127.", 0) == 0 || host == "::1" || host == "localhost"; }
}  // namespace

std::vector<std::string> exposure_warnings(const Config& c) {
  std::vector<std::string> out;
  if (c.socket_mode & 0007) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(c.socket_mode));
    out.push_back(std::string("[control] socket_mode ") + mode + " lets every local user connect to " + c.socket +
                  " and move the stand: give the rig's users a group ([control] socket_group) and use \"0660\"");
  }
  const bool tokens = !c.web.control_tokens.empty() || !c.web.token_file.empty();
  if (c.web.enabled && !c.web.listen.empty() && tokens && !is_loopback(listen_host(c.web.listen)))
    out.push_back("[web] listen " + c.web.listen +
                  " is off loopback over plain HTTP: the control tokens cross the network in clear. Listen on "
                  "127.0.0.1, or put a TLS reverse proxy in front ([web] unix)");
  return out;
}

Config load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path);
}

}  // namespace rig::control
