#pragma once
// The browser view's server: HTTP/1.1 and WebSocket (Boost.Beast) on rigd's own event
// loop, on a TCP address ([web] listen, 127.0.0.1 by default) and/or a Unix socket
// ([web] unix, for a reverse proxy). Requests go to web_routes.cpp; /ws is the live event
// stream (the control socket's subscriber events plus batched points, daemon.cpp).
// Nothing a browser does can hold the loop: request headers and bodies are capped (the
// parser's limits: 431/413), an idle or slow connection is closed after a timeout, a live
// client whose queue passes max_queued_messages is dropped, a flooding one is closed.
//
// The page's Abort is never locked out by a flood of connections. Past max_connections a
// new connection is still taken: the longest-idle one is closed to make room - an HTTP
// connection waiting for its next request (keep-alive) or sending one slowly, or a live
// view whose messages have not moved for a second; a live view that is being read is not
// idle. When nothing is idle the newcomer is taken on the reserved path: within
// reserved_deadline it may send one POST /api/abort, which is served as usual (token and
// all); anything else gets 503 "too many connections"; either way it is then closed. At
// most max_reserved such connections at once: past that the oldest is closed.
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "web_routes.hpp"

namespace rig::rigd {

struct WebLimits {
  std::size_t header_bytes = 8 * 1024;
  std::size_t body_bytes = 64 * 1024;
  std::size_t max_connections = 64;        // HTTP and WebSocket together; past it: above
  std::size_t max_reserved = 8;            // over-cap connections waiting to send an abort
  std::chrono::milliseconds reserved_deadline{std::chrono::seconds(2)};  // for their one request
  std::size_t max_queued_messages = 200;   // per live client: ~10 s of 20 Hz batches
  std::size_t ws_message_bytes = 4 * 1024; // a browser sends nothing but pings
  int ws_messages_per_s = 50;              // more than this from a client: closed
  std::chrono::milliseconds request_timeout{std::chrono::seconds(30)};
};

class LiveClient {
 public:
  virtual ~LiveClient() = default;
  virtual void send(const std::shared_ptr<const std::string>& message) = 0;
  virtual void close() = 0;
};

// A connection as the cap sees it (web_session.hpp's sessions register themselves).
class WebConnection {
 public:
  virtual ~WebConnection() = default;
  virtual bool open() const = 0;      // counts against the cap
  virtual bool reserved() const = 0;  // taken on the reserved path
  // Since when it has done nothing; nullopt: busy, or a live view being read.
  virtual std::optional<std::chrono::steady_clock::time_point> idle_since() const = 0;
  virtual void evict() = 0;
};

// Shared with the sessions: a session may be destroyed with the io_context, after the
// server (rigd's shutdown), and still takes itself out.
struct WebConnections {
  std::set<WebConnection*> all;
};

class WebServer {
 public:
  WebServer(boost::asio::io_context& io, WebApi api, control::WebAccess access, WebLimits limits = {});
  ~WebServer();
  void listen_tcp(const std::string& host_port);  // "127.0.0.1:8080"; throws on failure
  void listen_unix(const std::string& path);      // throws on failure
  void close();
  void broadcast(const std::string& message);     // to every live client
  std::size_t live_clients() const { return live_.size(); }
  std::uint16_t tcp_port() const;                 // the bound port (0 = none)
  // A TCP request's Host header against the listen address and [web] allowed_hosts
  // (rig::control::host_allowed, web_access.hpp: the DNS-rebinding guard).
  bool host_allowed(std::string_view host) const;

  // internal (web_session.hpp)
  const WebApi& api() const { return api_; }
  const control::WebAccess& access() const { return access_; }
  const WebLimits& limits() const { return limits_; }
  void add_live(const std::shared_ptr<LiveClient>& c) { live_.insert(c); }
  void forget_live(LiveClient* c);
  std::shared_ptr<WebConnections> connections() const { return connections_; }

 private:
  void accept_tcp();
  void accept_unix();
  bool admit();  // true: the newcomer takes a reserved slot
  bool evict_longest_idle(bool reserved);
  boost::asio::io_context& io_;
  WebApi api_;
  control::WebAccess access_;
  WebLimits limits_;
  std::unique_ptr<boost::asio::ip::tcp::acceptor> tcp_;
  std::string listen_host_;  // the address part of listen_tcp's HOST:PORT
  std::unique_ptr<boost::asio::local::stream_protocol::acceptor> unix_;
  std::string unix_path_;
  std::shared_ptr<WebConnections> connections_ = std::make_shared<WebConnections>();
  bool over_cap_ = false;  // in a burst of connections over the cap: logged once
  std::set<std::shared_ptr<LiveClient>> live_;
};

}  // namespace rig::rigd
