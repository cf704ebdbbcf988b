#pragma once
// The control socket: a Unix stream socket serving newline-delimited JSON
// (control_protocol.hpp). Who may connect is decided by the socket file's owner, group
// and mode (config [control]); each client's credentials (SO_PEERCRED) are logged.
// Oversized or malformed messages get an error reply; an oversized one also closes the
// connection. Subscribers get event lines pushed; a subscriber that falls more than
// ControlLimits::max_queued_events behind is dropped rather than slowing the event loop.
// The socket keeps accepting after an accept error (out of descriptors: it pauses
// accept_retry and tries again, logging once per burst); idle clients are closed after
// idle_timeout.
//
// A stop is never refused for want of a slot. Past max_clients a new client is still let
// in: the longest-idle client that is not a subscriber is closed to make room (a flood of
// idle connections goes first; `rig run` and `rig stand jog`, which subscribe, stay). When
// every slot is a subscriber, the newcomer is taken on the reserved path: within
// reserved_deadline it may send one stop-class request (abort, stand stop), which is served;
// any other request gets {"ok":false,"error":"too many control clients ..."}; either way it
// is then closed. At most max_reserved such clients at once: past that the oldest is closed.
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <set>
#include <string>

#include "rig/control/control_protocol.hpp"

namespace rig::rigd {

class ControlSession;

struct ControlLimits {
  std::size_t max_queued_events = 2000;  // per subscriber: 2000 events is ~20 s of frames
  // Well above what a lab uses (rig commands, a dashboard, tests holding 100 idle clients);
  // past it the longest-idle non-subscriber makes room, or the reserved path (above).
  std::size_t max_clients = 128;
  std::size_t max_reserved = 8;                          // over-cap clients waiting to send a stop
  std::chrono::milliseconds reserved_deadline{2000};     // for their one request
  // A client that sends nothing and reads nothing for this long is closed; a subscriber
  // waiting for events is not idle, one whose events are not read for this long is. 0: never.
  std::chrono::milliseconds idle_timeout{std::chrono::minutes(5)};
  std::chrono::milliseconds accept_retry{100};  // pause after an accept error (EMFILE, ENFILE)
};

class ControlServer {
 public:
  // handler returns the JSON reply line for a request (without newline).
  using Handler = std::function<std::string(const control::Request&, ControlSession&)>;

  ControlServer(boost::asio::io_context& io, Handler handler, ControlLimits limits = {});
  ~ControlServer();
  // Binds path (removing a stale socket file), applies mode and group. Throws on failure.
  void listen(const std::string& path, int mode, const std::string& group);
  void close();
  void broadcast(const std::string& event_line);  // to subscribers
  std::size_t subscriber_count() const;

  // internal
  void subscribe(const std::shared_ptr<ControlSession>& s);
  void forget(ControlSession* s);
  std::string handle(const control::Request& r, ControlSession& s) { return handler_(r, s); }
  const ControlLimits& limits() const { return limits_; }

 private:
  void accept();
  void accept_failed(const boost::system::error_code& ec);
  void admit(boost::asio::local::stream_protocol::socket sock);
  bool evict_longest_idle(bool reserved);
  boost::asio::io_context& io_;
  Handler handler_;
  ControlLimits limits_;
  std::unique_ptr<boost::asio::local::stream_protocol::acceptor> acceptor_;
  std::string path_;
  boost::asio::steady_timer accept_retry_timer_;
  bool accept_failing_ = false;  // in a burst of accept errors: logged once
  bool over_cap_ = false;        // in a burst of clients over the cap: logged once
  std::set<std::shared_ptr<ControlSession>> sessions_;  // the reserved ones too
  std::set<std::shared_ptr<ControlSession>> reserved_;
  std::set<std::shared_ptr<ControlSession>> subscribers_;
};

class ControlSession : public std::enable_shared_from_this<ControlSession> {
 public:
  // reserved: over the cap (ControlServer above): one stop-class request, then closed.
  ControlSession(boost::asio::local::stream_protocol::socket sock, ControlServer& server, bool reserved = false);
  void start();
  void send(const std::string& line);
  void close();
  int peer_uid() const { return uid_; }
  bool subscriber() const { return subscriber_; }
  bool reserved() const { return reserved_; }
  std::chrono::steady_clock::time_point last_activity() const { return last_activity_; }

 private:
  void read();
  void write_next();
  void arm_idle_timer();
  void answer(const std::string& line);
  boost::asio::local::stream_protocol::socket sock_;
  ControlServer& server_;
  boost::asio::steady_timer idle_timer_;
  std::chrono::steady_clock::time_point last_activity_;  // last request read or event written
  bool subscriber_ = false;
  bool reserved_ = false;
  boost::asio::streambuf buf_;
  std::deque<std::string> out_;
  bool writing_ = false;
  bool closed_ = false;
  bool closed_after_write_ = false;
  int uid_ = -1;
};

}  // namespace rig::rigd
