// The browser view's server against real clients on loopback: a live client that stops
// reading is dropped once its queue passes max_queued_messages, and the event loop goes on
// serving a client that reads every message (web_server.hpp: never wait for a browser);
// over the connection cap the longest idle makes room, or the reserved path lets an abort
// through; the Host header is checked (DNS rebinding); the live stream needs a token when
// [web] view_needs_token says so.
#include <gtest/gtest.h>

#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <sys/socket.h>
#include <unistd.h>

#include "web_server.hpp"

namespace rig::rigd {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

// A WebSocket client on its own io_context; a small receive buffer makes a client that does
// not read fill up quickly.
struct Client {
  asio::io_context io;
  beast::websocket::stream<tcp::socket> ws{io};
  void connect(std::uint16_t port, bool small_buffer) {
    ws.next_layer().open(tcp::v4());
    if (small_buffer) ws.next_layer().set_option(asio::socket_base::receive_buffer_size(4096));
    ws.next_layer().connect({asio::ip::make_address("127.0.0.1"), port});
    ws.handshake("127.0.0.1", "/ws");
  }
};

// Runs the server's loop until pred() holds or the deadline passes.
template <class Pred>
bool run_until(asio::io_context& io, Pred pred, std::chrono::milliseconds deadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!pred() && std::chrono::steady_clock::now() < end) {
    io.run_for(5ms);
    if (io.stopped()) io.restart();
  }
  return pred();
}

TEST(WebLive, AClientThatStopsReadingIsDroppedAndAReadingOneGetsEveryMessage) {
  asio::io_context io;
  WebLimits limits;
  limits.max_queued_messages = 8;
  WebServer server(io, WebApi{}, control::WebAccess{}, limits);
  server.listen_tcp("127.0.0.1:0");
  const std::uint16_t port = server.tcp_port();
  ASSERT_NE(port, 0);

  constexpr int kMessages = 400;
  const std::string payload(64 * 1024, 'x');  // 25 MB in all: far past any socket buffer
  Client stalled, reader;
  std::atomic<int> received{0};
  std::thread clients([&] {
    stalled.connect(port, true);
    reader.connect(port, false);
    beast::flat_buffer b;
    beast::error_code ec;
    while (received < kMessages) {
      reader.ws.read(b, ec);
      if (ec) break;
      b.consume(b.size());
      ++received;
    }
  });
  ASSERT_TRUE(run_until(io, [&] { return server.live_clients() == 2; }, 10s)) << server.live_clients();
  for (int k = 0; k < kMessages; ++k) {
    server.broadcast(payload);
    // The reader keeps up (its queue stays below the limit); the stalled client's grows.
    run_until(io, [&] { return received.load() >= k - 2; }, 5s);
  }
  EXPECT_TRUE(run_until(io, [&] { return received.load() == kMessages; }, 30s)) << received.load();
  EXPECT_EQ(server.live_clients(), 1u) << "the client that never read is still served";
  clients.join();
  EXPECT_EQ(received.load(), kMessages);
  server.close();
}

// One HTTP exchange on a blocking socket: sends request, returns all the server sent until
// it closed (or 5 s). Runs on a client thread while the test's thread pumps the server.
std::string http_exchange(std::uint16_t port, const std::string& request) {
  asio::io_context io;
  tcp::socket s(io);
  s.connect({asio::ip::make_address("127.0.0.1"), port});
  struct timeval tv{5, 0};
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  asio::write(s, asio::buffer(request));
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(s.native_handle(), buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

std::string request(const std::string& method, const std::string& target, const std::string& host,
                    const std::string& extra = "") {
  return method + " " + target + " HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n" + extra +
         "Content-Length: " + std::to_string(method == "POST" ? 2 : 0) + "\r\n\r\n" + (method == "POST" ? "{}" : "");
}

int status_of(const std::string& reply) { return reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : 0; }

// Pumps the server until the client's exchange is done.
std::string pumped(asio::io_context& io, std::future<std::string> f) {
  run_until(io, [&] { return f.wait_for(0ms) == std::future_status::ready; }, 20s);
  return f.get();
}

constexpr const char* kToken = "live-test-token-0123456789";

control::WebAccess token_access() {
  control::WebAccess a;
  a.control_tokens = {{"", kToken}};
  return a;
}

struct ApiCalls {
  int aborts = 0;
  WebApi api() {
    WebApi a;
    a.status = [] { return std::string(R"({"ok":true})"); };
    a.abort = [this](const std::string&, const std::string&) {
      ++aborts;
      return std::string(R"({"ok":true,"aborted":true})");
    };
    return a;
  }
};

// A flood of connections that say nothing: the newcomer is served, the longest idle one
// closed for it.
TEST(WebServerCap, OverTheCapTheLongestIdleConnectionMakesRoom) {
  asio::io_context io;
  WebLimits limits;
  limits.max_connections = 4;
  ApiCalls calls;
  WebServer server(io, calls.api(), token_access(), limits);
  server.listen_tcp("127.0.0.1:0");
  const auto port = server.tcp_port();
  asio::io_context cio;  // before the sockets on it: destroyed after them
  std::vector<std::unique_ptr<tcp::socket>> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(std::make_unique<tcp::socket>(cio));
    idle.back()->connect({asio::ip::make_address("127.0.0.1"), port});
    io.run_for(10ms);  // accepted in order: the first is the longest idle
  }
  const auto reply = pumped(io, std::async(std::launch::async, [&] {
    return http_exchange(port, request("POST", "/api/abort", "127.0.0.1", std::string("Authorization: Bearer ") + kToken + "\r\n"));
  }));
  EXPECT_EQ(status_of(reply), 200) << reply;
  EXPECT_EQ(calls.aborts, 1);
  // The first idle connection was closed: it reads EOF.
  struct timeval tv{5, 0};
  ::setsockopt(idle[0]->native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char c;
  boost::system::error_code ec;
  idle[0]->read_some(asio::buffer(&c, 1), ec);
  EXPECT_EQ(ec, asio::error::eof) << ec.message();
  server.close();
}

// Every connection a live view that is being read: nothing is idle, and a newcomer takes
// the reserved path - its abort is served, anything else gets 503; no live view is dropped.
TEST(WebServerCap, WithEveryConnectionALiveViewAnAbortStillGetsThrough) {
  asio::io_context io;
  WebLimits limits;
  limits.max_connections = 2;
  ApiCalls calls;
  WebServer server(io, calls.api(), token_access(), limits);
  server.listen_tcp("127.0.0.1:0");
  const auto port = server.tcp_port();
  Client a, b;
  std::thread viewers([&] {
    a.connect(port, false);
    b.connect(port, false);
  });
  ASSERT_TRUE(run_until(io, [&] { return server.live_clients() == 2; }, 10s));
  viewers.join();
  const auto busy = pumped(io, std::async(std::launch::async, [&] {
    return http_exchange(port, request("GET", "/api/status", "127.0.0.1"));
  }));
  EXPECT_EQ(status_of(busy), 503) << busy;
  EXPECT_NE(busy.find("only POST /api/abort"), std::string::npos) << busy;
  const auto abort = pumped(io, std::async(std::launch::async, [&] {
    return http_exchange(port, request("POST", "/api/abort", "127.0.0.1", std::string("X-Rig-Token: ") + kToken + "\r\n"));
  }));
  EXPECT_EQ(status_of(abort), 200) << abort;
  EXPECT_EQ(calls.aborts, 1);
  // The reserved path checks the token as usual.
  const auto no_token = pumped(io, std::async(std::launch::async, [&] {
    return http_exchange(port, request("POST", "/api/abort", "127.0.0.1"));
  }));
  EXPECT_EQ(status_of(no_token), 403) << no_token;
  EXPECT_EQ(server.live_clients(), 2u);
  server.close();
}

// DNS rebinding: a page on another name that resolves to 127.0.0.1 sends that name as Host.
TEST(WebServerHost, OnlyLocalhostTheListenAddressAndAllowedNamesAreServed) {
  asio::io_context io;
  ApiCalls calls;
  control::WebAccess access;
  access.allowed_hosts = {"rig.lab.example"};
  WebServer server(io, calls.api(), access);
  server.listen_tcp("127.0.0.1:0");
  const auto port = server.tcp_port();
  auto get = [&](const std::string& host) {
    return pumped(io, std::async(std::launch::async, [&] { return http_exchange(port, request("GET", "/api/status", host)); }));
  };
  const std::string p = ":" + std::to_string(port);
  for (const std::string& ok : std::vector<std::string>{"127.0.0.1" + p, "localhost" + p, "LocalHost", "rig.lab.example" + p,
                                                         "RIG.lab.example"})
    EXPECT_EQ(status_of(get(ok)), 200) << ok;
  for (const std::string& bad : std::vector<std::string>{"evil.example" + p, "10.1.2.3" + p, "[::1]" + p,
                                                          "rig.lab.example.evil.example", "localhost.evil.example"}) {
    const auto r = get(bad);
    EXPECT_EQ(status_of(r), 421) << bad << ": " << r;
    EXPECT_NE(r.find("allowed_hosts"), std::string::npos) << r;
  }
  server.close();
}

// [web] view_needs_token: the live stream needs a token (?token=, a browser's WebSocket
// cannot send a header).
TEST(WebServerView, TheLiveStreamNeedsATokenWhenViewingDoes) {
  asio::io_context io;
  control::WebAccess access = token_access();
  access.view_needs_token = true;
  WebServer server(io, WebApi{}, access);
  server.listen_tcp("127.0.0.1:0");
  const auto port = server.tcp_port();
  std::atomic<int> outcome{0};  // 1 refused, 2 accepted
  Client refused, accepted;  // outlive the thread: the accepted one stays connected
  std::thread client([&] {
    refused.ws.next_layer().connect({asio::ip::make_address("127.0.0.1"), port});
    beast::error_code ec;
    refused.ws.handshake("127.0.0.1", "/ws", ec);
    if (!ec) return;
    accepted.ws.next_layer().connect({asio::ip::make_address("127.0.0.1"), port});
    accepted.ws.handshake("127.0.0.1", std::string("/ws?token=") + kToken, ec);
    outcome = ec ? 1 : 2;
  });
  ASSERT_TRUE(run_until(io, [&] { return outcome != 0 || server.live_clients() == 1; }, 10s));
  run_until(io, [&] { return outcome != 0; }, 10s);
  client.join();
  EXPECT_EQ(outcome.load(), 2) << "without a token refused, with ?token= accepted";
  EXPECT_EQ(server.live_clients(), 1u);
  server.close();
}

}  // namespace
}  // namespace rig::rigd
