// The browser view's live stream against real WebSocket clients on loopback: a client that
// stops reading is dropped once its queue passes max_queued_messages, and the event loop
// goes on serving a client that reads every message (web_server.hpp: never wait for a
// browser). web_server.cpp is compiled in (it belongs to the rigd executable).
#include <gtest/gtest.h>

#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>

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
  WebServer server(io, WebApi{}, WebAccess{}, limits);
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

}  // namespace
}  // namespace rig::rigd
