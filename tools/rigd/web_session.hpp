#pragma once
// One browser connection (web_server.hpp): HttpSession reads requests with Beast's parser
// under the server's limits and answers them through route(); an upgrade on /ws becomes a
// LiveSession, which pushes the event stream with a bounded queue and drops a client that
// does not keep up (never waits for it). Templates over the socket type: TCP or Unix.
#include <spdlog/spdlog.h>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>

#include "web_server.hpp"

namespace rig::rigd::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace asio = boost::asio;

template <class Socket>
class LiveSession : public LiveClient, public WebConnection, public std::enable_shared_from_this<LiveSession<Socket>> {
 public:
  LiveSession(Socket sock, WebServer& server)
      : ws_(std::move(sock)), server_(server), connections_(server.connections()),
        last_progress_(std::chrono::steady_clock::now()) {
    connections_->all.insert(this);
  }
  ~LiveSession() override { connections_->all.erase(this); }

  bool open() const override { return !closed_; }
  bool reserved() const override { return false; }
  // Being read: nothing queued, or a message written within the last second.
  std::optional<std::chrono::steady_clock::time_point> idle_since() const override {
    if (closed_ || out_.empty() || std::chrono::steady_clock::now() - last_progress_ < std::chrono::seconds(1))
      return std::nullopt;
    return last_progress_;
  }
  void evict() override {
    spdlog::info("web: a live client whose messages do not move closed to make room");
    close();
  }

  void start(http::request<http::string_body> req) {
    ws_.read_message_max(server_.limits().ws_message_bytes);
    auto self = this->shared_from_this();
    ws_.async_accept(req, [this, self](beast::error_code ec) {
      if (ec) return close();
      accepted_ = true;
      server_.add_live(self);
      window_start_ = std::chrono::steady_clock::now();
      read();
      write_next();
    });
  }

  void send(const std::shared_ptr<const std::string>& m) override {
    if (closed_ || !accepted_) return;
    if (out_.size() >= server_.limits().max_queued_messages) {
      spdlog::warn("web: a live client is not reading ({} messages queued): dropped", out_.size());
      return close();
    }
    out_.push_back(m);
    if (!writing_) write_next();
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).shutdown(Socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).close(ec);
    auto self = this->shared_from_this();
    server_.forget_live(this);
    asio::post(ws_.get_executor(), [self] {});
  }

 private:
  // Whatever the browser sends is read and dropped; over ws_messages_per_s it is a flood.
  void read() {
    auto self = this->shared_from_this();
    ws_.async_read(in_, [this, self](beast::error_code ec, std::size_t) {
      if (closed_) return;
      if (ec) return close();
      in_.consume(in_.size());
      const auto now = std::chrono::steady_clock::now();
      if (now - window_start_ >= std::chrono::seconds(1)) {
        window_start_ = now;
        in_window_ = 0;
      }
      if (++in_window_ > server_.limits().ws_messages_per_s) {
        spdlog::warn("web: a live client sent over {} messages/s: closed", server_.limits().ws_messages_per_s);
        return close();
      }
      read();
    });
  }

  void write_next() {
    if (closed_ || out_.empty()) {
      writing_ = false;
      return;
    }
    writing_ = true;
    auto self = this->shared_from_this();
    ws_.text(true);
    ws_.async_write(asio::buffer(*out_.front()), [this, self](beast::error_code ec, std::size_t) {
      if (closed_) return;
      if (ec) return close();
      last_progress_ = std::chrono::steady_clock::now();
      out_.pop_front();
      write_next();
    });
  }

  beast::websocket::stream<Socket> ws_;
  WebServer& server_;
  std::shared_ptr<WebConnections> connections_;
  std::chrono::steady_clock::time_point last_progress_;  // accepted, or the last message written
  beast::flat_buffer in_;
  std::deque<std::shared_ptr<const std::string>> out_;
  bool writing_ = false, closed_ = false, accepted_ = false;
  std::chrono::steady_clock::time_point window_start_;
  int in_window_ = 0;
};

template <class Socket>
class HttpSession : public WebConnection, public std::enable_shared_from_this<HttpSession<Socket>> {
 public:
  // reserved: over the cap (web_server.hpp): one POST /api/abort, then closed.
  HttpSession(Socket sock, WebServer& server, bool via_unix, bool reserved)
      : sock_(std::move(sock)), server_(server), connections_(server.connections()), via_unix_(via_unix),
        reserved_(reserved), timer_(sock_.get_executor()), last_activity_(std::chrono::steady_clock::now()) {
    connections_->all.insert(this);
  }
  ~HttpSession() override { connections_->all.erase(this); }

  void start() { read(); }

  bool open() const override { return !closed_ && !upgraded_; }  // an upgraded one is its LiveSession
  bool reserved() const override { return reserved_; }
  // Waiting for a request (keep-alive), reading one, or writing a reply: idle since the
  // last request read or reply written.
  std::optional<std::chrono::steady_clock::time_point> idle_since() const override {
    if (!open()) return std::nullopt;
    return last_activity_;
  }
  void evict() override { close(); }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(server_.limits().header_bytes));
    parser_->body_limit(server_.limits().body_bytes);
    arm_timer();
    auto self = this->shared_from_this();
    http::async_read(sock_, buf_, *parser_, [this, self](beast::error_code ec, std::size_t) {
      timer_.cancel();
      if (closed_) return;
      last_activity_ = std::chrono::steady_clock::now();
      if (ec == http::error::end_of_stream || ec == asio::error::operation_aborted) return close();
      if (ec == http::error::header_limit) return fail(431, "request header over the limit");
      if (ec == http::error::body_limit) return fail(413, "request body over the limit");
      if (ec) return fail(400, "malformed request");
      on_request(parser_->release());
    });
  }

  // A connection that sends nothing (or a header a byte at a time) is closed.
  void arm_timer() {
    timer_.expires_after(reserved_ ? server_.limits().reserved_deadline : server_.limits().request_timeout);
    auto self = this->shared_from_this();
    timer_.async_wait([this, self](beast::error_code ec) {
      if (!ec) close();
    });
  }

  // On the reserved path only the abort is served (web_server.hpp).
  bool served_when_reserved(const http::request<http::string_body>& req) const {
    const std::string_view target(req.target().data(), req.target().size());
    return req.method() == http::verb::post && !beast::websocket::is_upgrade(req) &&
           target.substr(0, target.find('?')) == "/api/abort";
  }

  // On TCP only: behind the Unix socket the proxy answers for the names it serves.
  bool host_refused(const http::request<http::string_body>& req) {
    if (via_unix_) return false;
    const auto host = req[http::field::host];
    if (host.empty()) {
      fail(400, "the request has no Host header");
      return true;
    }
    if (server_.host_allowed(std::string_view(host.data(), host.size()))) return false;
    spdlog::warn("web: a request for another host name refused (DNS-rebinding guard; [web] allowed_hosts)");
    fail(421, "this server does not answer to that Host name: only localhost, the address it listens on, and the "
              "names in [web] allowed_hosts (a guard against DNS rebinding); add the name there if it is this rig's");
    return true;
  }

  void on_request(http::request<http::string_body> req) {
    if (host_refused(req)) return;
    if (reserved_ && !served_when_reserved(req))
      return fail(503, "too many connections (at most " + std::to_string(server_.limits().max_connections) +
                           "): only POST /api/abort is served now; try again later");
    if (beast::websocket::is_upgrade(req)) {
      const std::string_view target(req.target().data(), req.target().size());
      if (target.substr(0, target.find('?')) != "/ws") return fail(404, "the live stream is /ws");
      if (!may_view(with_query_token(web_request(req)), server_.access())) return fail(403, kViewNeedsToken);
      upgraded_ = true;
      auto live = std::make_shared<LiveSession<Socket>>(std::move(sock_), server_);
      live->start(std::move(req));
      return;
    }
    const WebRequest r = web_request(req);
    WebReply reply;
    try {
      reply = route(r, server_.api(), server_.access());
    } catch (const std::exception& e) {
      spdlog::error("web: {} {}: {}", r.method, r.target, e.what());
      reply = {500, "application/json", R"({"ok":false,"error":"internal error"})", {}};
    }
    respond(std::move(reply), req.version(), req.keep_alive() && !reserved_, req.method() == http::verb::head);
  }

  WebRequest web_request(const http::request<http::string_body>& req) const {
    WebRequest r;
    r.method = std::string(req.method_string());
    r.target = std::string(req.target());
    r.body = req.body();
    r.via_unix_socket = via_unix_;
    const auto auth = req[http::field::authorization];
    if (auth.starts_with("Bearer ")) r.token = std::string(auth.substr(7));
    else r.token = std::string(req["X-Rig-Token"]);
    // The proxy's user header only where a proxy is (the Unix socket): on TCP anyone could set it.
    const auto& user_header = server_.access().proxy_user_header;
    if (via_unix_ && !user_header.empty()) r.proxy_user = std::string(req[user_header]);
    return r;
  }
  // The WebSocket's token: a browser cannot set headers on it, so ?token= (route() does
  // the same for the other requests).
  static WebRequest with_query_token(WebRequest r) {
    if (!r.token.empty()) return r;
    if (const auto t = parse_target(r.target); t && t->query.count("token")) r.token = t->query.at("token");
    return r;
  }

  void fail(int status, const std::string& why) {
    respond({status, "application/json", R"({"ok":false,"error":")" + why + R"("})", {}}, 11, false, false);
  }

  // A HEAD answer is the GET's header, Content-Length included, with no body (RFC 9110
  // 9.3.2): an empty_body response whose length is set by hand.
  void respond(WebReply reply, unsigned version, bool keep_alive, bool head) {
    if (!head) {
      auto res = make_response<http::string_body>(reply, version, keep_alive);
      res->body() = std::move(reply.body);
      res->prepare_payload();
      return write(std::move(res), keep_alive);
    }
    auto res = make_response<http::empty_body>(reply, version, keep_alive);
    res->content_length(reply.body.size());
    write(std::move(res), keep_alive);
  }

  template <class Body>
  static std::shared_ptr<http::response<Body>> make_response(const WebReply& reply, unsigned version, bool keep_alive) {
    auto res = std::make_shared<http::response<Body>>(static_cast<http::status>(reply.status), version);
    res->set(http::field::server, "rigd");
    res->set(http::field::content_type, reply.content_type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    if (!reply.disposition.empty()) res->set(http::field::content_disposition, reply.disposition);
    res->keep_alive(keep_alive);
    return res;
  }

  template <class Response>
  void write(std::shared_ptr<Response> res, bool keep_alive) {
    auto self = this->shared_from_this();
    http::async_write(sock_, *res, [this, self, res, keep_alive](beast::error_code ec, std::size_t) {
      last_activity_ = std::chrono::steady_clock::now();
      if (ec || !keep_alive) return close();
      read();
    });
  }

  void close() {
    closed_ = true;
    beast::error_code ec;
    timer_.cancel();
    sock_.shutdown(Socket::shutdown_both, ec);
    sock_.close(ec);
  }

  Socket sock_;
  WebServer& server_;
  std::shared_ptr<WebConnections> connections_;
  bool via_unix_;
  bool reserved_;
  bool upgraded_ = false;
  bool closed_ = false;
  asio::steady_timer timer_;
  std::chrono::steady_clock::time_point last_activity_;
  beast::flat_buffer buf_;  // bounded by the parser's header and body limits
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace rig::rigd::web
