// The browser view's routing (tools/rigd/web_routes.cpp) and its [web] configuration.
#include <gtest/gtest.h>

#include "rig/control/config.hpp"
#include "web_routes.hpp"

namespace {

using rig::rigd::WebRequest;

struct FakeDaemon {
  int starts = 0, aborts = 0;
  std::string asked_file, started_by, caller;
  std::map<std::string, std::string> filters;
  rig::rigd::WebApi api() {
    rig::rigd::WebApi a;
    a.status = [] { return std::string(R"({"ok":true})"); };
    a.start = [this](std::int64_t, const std::string&, const std::string& op, const std::string& who) {
      ++starts;
      started_by = op;
      caller = who;
      return std::string(R"({"ok":false,"error":"trial 3 is running"})");
    };
    a.abort = [this](const std::string&, const std::string& who) {
      ++aborts;
      caller = who;
      return std::string(R"({"ok":true,"aborted":true})");
    };
    a.specimens_and_methods = a.calibration = a.status;
    a.trials = [this](const std::map<std::string, std::string>& f) {
      filters = f;
      return std::string("{}");
    };
    a.trial = [](std::int64_t id) { return id == 7 ? std::optional<std::string>("{}") : std::nullopt; };
    a.download = [](std::int64_t id, const std::string& k) {
      return id == 7 ? std::optional<std::string>("csv of " + k) : std::nullopt;
    };
    a.static_file = [this](const std::string& rel) {
      asked_file = rel;
      return std::optional<std::string>("<html>");
    };
    return a;
  }
};

const rig::control::WebAccess kAccess{{{"", "lab-token-0123456789"}}, ""};

TEST(WebRoutes, ControlNeedsTheTokenOrTheUnixSocket) {
  FakeDaemon d;
  auto api = d.api();
  auto r = route(WebRequest{"POST", "/api/abort", "{}", "", false}, api, kAccess);
  EXPECT_EQ(r.status, 403);
  EXPECT_NE(r.body.find("token"), std::string::npos);
  EXPECT_EQ(route(WebRequest{"POST", "/api/abort", "{}", "lab-token-012345678X", false}, api, kAccess).status, 403);
  EXPECT_EQ(d.aborts, 0);
  EXPECT_EQ(route(WebRequest{"POST", "/api/abort", "{}", "lab-token-0123456789", false}, api, kAccess).status, 200);
  EXPECT_EQ(route(WebRequest{"POST", "/api/abort", "{}", "", true}, api, kAccess).status, 200);
  EXPECT_EQ(d.aborts, 2);
}

TEST(WebRoutes, AStartTheDaemonRefusesIsA409WithItsReason) {
  FakeDaemon d;
  auto api = d.api();
  auto r = route(WebRequest{"POST", "/api/start", R"({"specimen_id":1,"method":"paper-500"})", "lab-token-0123456789"},
                 api, kAccess);
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(r.body.find("trial 3 is running"), std::string::npos);
  EXPECT_EQ(route(WebRequest{"POST", "/api/start", R"({"method":1})", "lab-token-0123456789"}, api, kAccess).status, 400);
  EXPECT_EQ(route(WebRequest{"GET", "/api/start", "", "lab-token-0123456789"}, api, kAccess).status, 405);
  EXPECT_EQ(d.starts, 1);
}

TEST(WebRoutes, StaticPathsStayInsideTheStaticDir) {
  for (const char* bad : {"/../etc/passwd", "/a/../../b", "/.git/config", "/a//b", "/a/", "/x%00.html", "/sp%20ace",
                          "/%2e%2e/x", "/a..b.js", "/apY/trca..cs7/t.c"}) {
    const auto t = rig::rigd::parse_target(bad);  // a NUL is refused already here
    EXPECT_FALSE(t && rig::rigd::static_relative_path(t->path)) << bad;
  }
  EXPECT_EQ(rig::rigd::static_relative_path("/"), "index.html");
  EXPECT_EQ(rig::rigd::static_relative_path("/uPlot.min.css"), "uPlot.min.css");
  FakeDaemon d;
  auto api = d.api();
  EXPECT_EQ(route(WebRequest{"GET", "/%2e%2e/etc/passwd"}, api, kAccess).status, 404);
  EXPECT_EQ(d.asked_file, "");
  EXPECT_EQ(route(WebRequest{"GET", "/%zz"}, api, kAccess).status, 400);
}

TEST(WebRoutes, TrialsFiltersAndDownloads) {
  FakeDaemon d;
  auto api = d.api();
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials?texture=sandy+loam&water=20&method=paper%2D500"}, api, kAccess).status, 200);
  EXPECT_EQ(d.filters["texture"], "sandy loam");
  EXPECT_EQ(d.filters["method"], "paper-500");
  auto csv = route(WebRequest{"GET", "/api/trials/7/meta.csv"}, api, kAccess);
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(csv.body, "csv of meta.csv");
  EXPECT_NE(csv.disposition.find("trial-7.meta.csv"), std::string::npos);
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials/8"}, api, kAccess).status, 404);
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials/7/passwd"}, api, kAccess).status, 404);
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials/99999999999999999999"}, api, kAccess).status, 404);
}

// anna's token stores anna, whatever the body's operator or a user header on TCP says;
// behind the proxy (Unix socket, proxy_user_header set) the header names the user.
TEST(WebRoutes, AStartIsStoredAsTheTokensOrTheProxysUser) {
  const rig::control::WebAccess access{{{"anna", "anna-token-0123456789"}, {"", "lab-token-0123456789"}}, "X-Remote-User"};
  const std::string start = R"({"specimen_id":1,"method":"paper-500"})";
  FakeDaemon d;
  auto api = d.api();
  auto tcp = [&](const std::string& body, const std::string& token, const std::string& header) {
    return route(WebRequest{"POST", "/api/start", body, token, false, header}, api, access).status;
  };
  EXPECT_EQ(tcp(start, "anna-token-0123456789", "bob"), 409);  // the fake daemon refuses: it was asked
  EXPECT_EQ(d.started_by, "anna");
  EXPECT_EQ(d.caller, "anna (web)") << "the record's caller: the token's user and the transport";
  EXPECT_EQ(tcp(R"({"specimen_id":1,"method":"paper-500","operator":"anna"})", "anna-token-0123456789", ""), 409);
  EXPECT_EQ(d.started_by, "anna");
  EXPECT_EQ(tcp(R"({"specimen_id":1,"method":"paper-500","operator":"bob"})", "anna-token-0123456789", ""), 403);
  EXPECT_EQ(tcp(start, "anna-token-012345678X", ""), 403);  // a wrong token
  EXPECT_EQ(tcp(start, "", "anna"), 403);                    // the header on TCP names nobody
  EXPECT_EQ(d.starts, 2);
  // A plain token: the body's operator, else "web" (as before tokens had users).
  EXPECT_EQ(tcp(R"({"specimen_id":1,"method":"paper-500","operator":"carl"})", "lab-token-0123456789", ""), 409);
  EXPECT_EQ(d.started_by, "carl");
  EXPECT_EQ(tcp(start, "lab-token-0123456789", ""), 409);
  EXPECT_EQ(d.started_by, "web");
  EXPECT_EQ(d.caller, "web") << "a plain token names nobody: the caller is the transport";
  // The Unix socket: the proxy's header, which a token does not override; none: refused.
  auto unix_start = [&](const std::string& token, const std::string& header) {
    return route(WebRequest{"POST", "/api/start", start, token, true, header}, api, access).status;
  };
  EXPECT_EQ(unix_start("anna-token-0123456789", "dora"), 409);
  EXPECT_EQ(d.started_by, "dora");
  EXPECT_EQ(d.caller, "dora (web)");
  EXPECT_EQ(route(WebRequest{"POST", "/api/abort", "{}", "anna-token-0123456789"}, api, access).status, 200);
  EXPECT_EQ(d.caller, "anna (web)") << "an abort names its caller too";
  EXPECT_EQ(unix_start("anna-token-0123456789", ""), 403);
  EXPECT_EQ(unix_start("", "dora smith"), 403);
  EXPECT_EQ(d.starts, 5);
  auto who = route(WebRequest{"GET", "/api/access", "", "anna-token-0123456789"}, api, access);
  EXPECT_NE(who.body.find(R"("user":"anna")"), std::string::npos) << who.body;
  // Without proxy_user_header the Unix socket controls unnamed, as before.
  EXPECT_EQ(route(WebRequest{"POST", "/api/start", start, "", true, "dora"}, api, kAccess).status, 409);
  EXPECT_EQ(d.started_by, "web");
}

TEST(WebConfig, TokensHaveUsersInTheTomlAndTheTokenFile) {
  const auto c = rig::control::parse_config(
      "[web]\nproxy_user_header = \"X-Remote-User\"\n"
      "control_tokens = [\"0123456789abcdef\", {user = \"anna\", token = \"anna-0123456789ab\"}]\n", "rigd.toml");
  ASSERT_EQ(c.web.control_tokens.size(), 2u);
  EXPECT_EQ(c.web.control_tokens[0].user, "");
  EXPECT_EQ(c.web.control_tokens[1].user, "anna");
  EXPECT_EQ(c.web.control_tokens[1].token, "anna-0123456789ab");
  EXPECT_EQ(c.web.proxy_user_header, "X-Remote-User");
  for (const char* bad : {"control_tokens = [{user = \"anna\"}]", "control_tokens = [{user = \"a b\", token = \"0123456789abcdef\"}]",
                          "control_tokens = [{user = \"anna\", token = \"0123456789abcdef\", role = 1}]",
                          "control_tokens = [1]", "proxy_user_header = \"X Remote\""})
    EXPECT_THROW(rig::control::parse_config(std::string("[web]\n") + bad + "\n", "rigd.toml"), std::runtime_error) << bad;
  const auto f = rig::control::parse_token_lines("# lab\n\nanna  anna-0123456789ab\n0123456789abcdef\n", "tokens");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].user, "anna");
  EXPECT_EQ(f[0].token, "anna-0123456789ab");
  EXPECT_EQ(f[1].user, "");
  EXPECT_THROW(rig::control::parse_token_lines("anna short\n", "tokens"), std::runtime_error);
  EXPECT_THROW(rig::control::parse_token_lines("a b c\n", "tokens"), std::runtime_error);
  EXPECT_THROW(rig::control::parse_token_lines("an\"na 0123456789abcdef\n", "tokens"), std::runtime_error);
}

TEST(WebConfig, OffByDefaultOnLoopbackAndTokensChecked) {
  const auto d = rig::control::default_config();
  EXPECT_FALSE(d.web.enabled);
  EXPECT_EQ(d.web.listen, "127.0.0.1:8080");
  const auto c = rig::control::parse_config("[web]\nenabled = true\nunix = \"/run/soilrig/web.sock\"\n"
                                         "control_tokens = [\"0123456789abcdef\"]\n", "rigd.toml");
  EXPECT_TRUE(c.web.enabled);
  EXPECT_EQ(c.web.unix_socket, "/run/soilrig/web.sock");
  ASSERT_EQ(c.web.control_tokens.size(), 1u);
  EXPECT_THROW(rig::control::parse_config("[web]\ncontrol_tokens = [\"short\"]\n", "rigd.toml"), std::runtime_error);
  EXPECT_THROW(rig::control::parse_config("[web]\nenabled = 1\n", "rigd.toml"), std::runtime_error);
  EXPECT_THROW(rig::control::parse_config("[web]\nport = 80\n", "rigd.toml"), std::runtime_error);
  EXPECT_FALSE(rig::control::load_config(std::string(RIG_SOURCE_DIR) + "/systemd/rigd.toml").web.enabled);
}

// [web] view_needs_token: the data (status, trials, the raw CSVs) needs a token as control
// does - in the header or as ?token= (a download link) - or the Unix socket; the pages
// (no data) and /api/access stay open. Off, as before: open to whoever reaches the listener.
TEST(WebRoutes, ViewingNeedsATokenWhenTheConfigSaysSo) {
  FakeDaemon d;
  auto api = d.api();
  rig::control::WebAccess closed;
  closed.control_tokens = {{"anna", "anna-token-0123456789"}};
  closed.view_needs_token = true;
  for (const char* data : {"/api/trials/7/csv", "/api/trials/7/meta.csv", "/api/trials", "/api/trials/7", "/api/status",
                           "/api/catalogue", "/api/calibration"}) {
    EXPECT_EQ(route(WebRequest{"GET", data}, api, kAccess).status, 200) << data << ": open by default";
    const auto r = route(WebRequest{"GET", data}, api, closed);
    EXPECT_EQ(r.status, 403) << data;
    EXPECT_NE(r.body.find("view_needs_token"), std::string::npos) << r.body;
    EXPECT_EQ(route(WebRequest{"GET", data, "", "anna-token-0123456789"}, api, closed).status, 200) << data;
    EXPECT_EQ(route(WebRequest{"GET", data, "", "", true}, api, closed).status, 200) << data << ": the Unix socket";
    EXPECT_EQ(route(WebRequest{"GET", data, "", "wrong-token-0123456789"}, api, closed).status, 403) << data;
  }
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials/7/csv?token=anna-token-0123456789"}, api, closed).status, 200);
  EXPECT_EQ(route(WebRequest{"GET", "/api/trials/7/csv?token=nope"}, api, closed).status, 403);
  EXPECT_EQ(route(WebRequest{"GET", "/"}, api, closed).status, 200) << "the page itself holds no data";
  EXPECT_EQ(route(WebRequest{"GET", "/api/access"}, api, closed).status, 200);
  EXPECT_FALSE(rig::rigd::may_view(WebRequest{"GET", "/ws"}, closed));
  EXPECT_TRUE(rig::rigd::may_view(WebRequest{"GET", "/ws"}, kAccess));
}

TEST(WebHost, LocalhostTheListenAddressAndTheAllowedNames) {
  using rig::control::host_allowed;
  const std::vector<std::string> names{"rig.lab.example"};
  EXPECT_TRUE(host_allowed("127.0.0.1:8080", "127.0.0.1", {}));
  EXPECT_TRUE(host_allowed("localhost:8080", "127.0.0.1", {}));
  EXPECT_TRUE(host_allowed("localhost.", "127.0.0.1", {}));
  EXPECT_TRUE(host_allowed("Rig.Lab.Example:8080", "127.0.0.1", names));
  EXPECT_TRUE(host_allowed("[::1]:8080", "::1", {}));
  EXPECT_TRUE(host_allowed("192.168.1.20:8080", "0.0.0.0", {})) << "listening on every address: any address";
  EXPECT_TRUE(host_allowed("[fe80::1]", "::", {}));
  EXPECT_FALSE(host_allowed("evil.example", "127.0.0.1", {}));
  EXPECT_FALSE(host_allowed("evil.example", "0.0.0.0", names)) << "a name is never implied by the address";
  EXPECT_FALSE(host_allowed("127.0.0.2", "127.0.0.1", {}));
  EXPECT_FALSE(host_allowed("rig.lab.example.evil.example", "127.0.0.1", names));
  EXPECT_FALSE(host_allowed("", "127.0.0.1", {}));
  EXPECT_FALSE(host_allowed("[::1", "::1", {}));
  EXPECT_FALSE(host_allowed("a:b:c", "0.0.0.0", {}));
}

TEST(WebConfig, AllowedHostsAndViewNeedsTokenAreRead) {
  const auto c = rig::control::parse_config("[web]\nallowed_hosts = [\"rig.lab.example\", \"rig\"]\nview_needs_token = true\n",
                                         "rigd.toml");
  EXPECT_EQ(c.web.allowed_hosts, (std::vector<std::string>{"rig.lab.example", "rig"}));
  EXPECT_TRUE(c.web.view_needs_token);
  EXPECT_FALSE(rig::control::default_config().web.view_needs_token);
  auto error_of = [](const std::string& toml) {
    try {
      rig::control::parse_config(toml, "rigd.toml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto port = error_of("[web]\nallowed_hosts = [\"rig.lab.example:8080\"]\n");
  EXPECT_NE(port.find("rigd.toml:2"), std::string::npos) << port;
  EXPECT_NE(port.find("web.allowed_hosts"), std::string::npos) << port;
  EXPECT_NE(port.find("not a host name"), std::string::npos) << port;
  EXPECT_NE(error_of("[web]\nallowed_hosts = \"rig\"\n").find("array"), std::string::npos);
  EXPECT_NE(error_of("[web]\nview_needs_token = \"yes\"\n").find("web.view_needs_token"), std::string::npos);
}

// Start-up warnings: a control socket others may open, tokens over plain HTTP off loopback.
TEST(WebConfig, ExposureIsWarnedAbout) {
  using rig::control::exposure_warnings;
  auto warnings = [](const std::string& toml) { return exposure_warnings(rig::control::parse_config(toml, "rigd.toml")); };
  EXPECT_TRUE(warnings("").empty());
  EXPECT_TRUE(warnings("[control]\nsocket_mode = \"0660\"\n").empty());
  EXPECT_TRUE(warnings("[control]\nsocket_mode = \"0600\"\n").empty());
  for (const char* wide : {"0666", "0661", "0664", "0777"}) {
    const auto w = warnings(std::string("[control]\nsocket_mode = \"") + wide + "\"\n");
    ASSERT_EQ(w.size(), 1u) << wide;
    EXPECT_NE(w[0].find(std::string("socket_mode ") + wide), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("every local user"), std::string::npos) << w[0];
  }
  const std::string tokens = "control_tokens = [\"0123456789abcdef\"]\n";
  const auto off = warnings("[web]\nenabled = true\nlisten = \"0.0.0.0:8080\"\n" + tokens);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_NE(off[0].find("[web] listen 0.0.0.0:8080 is off loopback over plain HTTP"), std::string::npos) << off[0];
  EXPECT_EQ(warnings("[web]\nenabled = true\nlisten = \"192.168.1.20:8080\"\ntoken_file = \"/etc/t\"\n").size(), 1u);
  EXPECT_TRUE(warnings("[web]\nenabled = true\nlisten = \"127.0.0.1:8080\"\n" + tokens).empty());
  EXPECT_TRUE(warnings("[web]\nenabled = true\nlisten = \"[::1]:8080\"\n" + tokens).empty());
  EXPECT_TRUE(warnings("[web]\nenabled = true\nlisten = \"0.0.0.0:8080\"\n").empty()) << "no tokens: nothing to leak";
  EXPECT_TRUE(warnings("[web]\nlisten = \"0.0.0.0:8080\"\n" + tokens).empty()) << "the web is off";
}

}  // namespace
