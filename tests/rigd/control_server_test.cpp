// rigd's control socket server (tools/rigd/control_server.cpp) against real Unix-socket
// clients: a subscriber that stops reading, accept errors, the client cap (the longest idle
// makes room, the reserved path for a stop), idle clients.
// The server runs on this thread's io_context; clients are plain blocking sockets.
#include <gtest/gtest.h>
#include <poll.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "control_server.hpp"

// Under ASan, freed memory is filled: the std::set node that broadcast() stood on when the
// subscriber was erased is walked by libstdc++'s (uninstrumented) _Rb_tree_increment,
// which ASan cannot see reading freed memory; with the fill that walk crashes instead of
// silently reading stale pointers, so a use after erase shows in this test. ASAN_OPTIONS
// from the environment still take precedence.
#if defined(__SANITIZE_ADDRESS__)
#define RIG_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIG_ASAN 1
#endif
#endif
#ifdef RIG_ASAN
extern "C" const char* __asan_default_options() { return "max_free_fill_size=4096:free_fill_byte=255"; }
#endif

namespace {

namespace asio = boost::asio;
using rig::rigd::ControlServer;
using rig::rigd::ControlSession;
using rig::control::Request;
using namespace std::chrono_literals;

std::string socket_path(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("rigd-cs-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string ok_reply(const Request&, ControlSession&) { return R"({"ok":true})"; }

class Client {
 public:
  explicit Client(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path.copy(a.sun_path, sizeof a.sun_path - 1);
    connected_ = fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Client() {
    if (fd_ >= 0) ::close(fd_);
  }
  Client(const Client&) = delete;
  bool connected() const { return connected_; }
  int fd() const { return fd_; }
  void send_line(const std::string& s) {
    const std::string l = s + "\n";
    ASSERT_EQ(::write(fd_, l.data(), l.size()), static_cast<ssize_t>(l.size()));
  }
  // One line, or "" at EOF, or "<timeout>"; pumps `pump` (the server's io) while waiting.
  std::string read_line(std::chrono::milliseconds timeout, const std::function<void()>& pump = {}) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (auto nl = pending_.find('\n'); nl != std::string::npos) {
        std::string l = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        return l;
      }
      if (pump) pump();
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, pump ? 1 : 10) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) return "";
      pending_.append(buf, static_cast<std::size_t>(n));
    }
    return "<timeout>";
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string pending_;
};

// Runs io until done() or the timeout; true if done() became true.
bool run_until(asio::io_context& io, const std::function<bool()>& done, std::chrono::milliseconds timeout = 5s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    io.run_for(2ms);
  }
  return true;
}

// A subscriber that never reads fills its socket buffer, then its queue: it is dropped
// from inside broadcast(). The server must survive (under ASan: no use of the erased
// subscriber) and the subscriber that reads must get every event.
TEST(ControlServer, SubscriberThatStopsReadingIsDroppedOthersStillGetEvents) {
  asio::io_context io;
  rig::rigd::ControlLimits limits;
  limits.max_queued_events = 4;
  ControlServer server(io, ok_reply, limits);
  const auto path = socket_path("stuck.sock");
  server.listen(path, 0600, "");
  Client stuck(path), reader(path);
  ASSERT_TRUE(stuck.connected() && reader.connected());
  stuck.send_line(R"({"cmd":"subscribe"})");
  reader.send_line(R"({"cmd":"subscribe"})");
  ASSERT_TRUE(run_until(io, [&] { return server.subscriber_count() == 2; }));
  auto pump = [&] { io.run_for(1ms); };
  ASSERT_EQ(reader.read_line(5s, pump), R"({"ok":true})");

  const std::string event = R"({"event":"frame","pad":")" + std::string(32 * 1024, 'x') + R"("})";
  int received = 0;
  for (int i = 0; i < 100; ++i) {
    server.broadcast(event);
    if (reader.read_line(5s, pump) == event) ++received;
  }
  EXPECT_EQ(received, 100);
  EXPECT_EQ(server.subscriber_count(), 1u);  // the stuck one was dropped
  server.close();
}

// Out of file descriptors (EMFILE) the accept fails; the server keeps accepting once
// descriptors are free again. The server runs in a forked child with RLIMIT_NOFILE
// lowered, exhausts it, frees it after 600 ms; the client (this process) must be answered.
TEST(ControlServer, AcceptResumesAfterFileDescriptorsRunOut) {
  const auto path = socket_path("emfile.sock");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(ready[0]);
    asio::io_context io;
    rig::rigd::ControlLimits limits;
    limits.accept_retry = 50ms;
    ControlServer server(io, ok_reply, limits);
    server.listen(path, 0600, "");
    // One timer round before the descriptors run out: under UBSan the first check of a
    // polymorphic call (here the timer queue's, which the accept retry uses) reads
    // /proc/self/maps, which fails with EMFILE and is then reported as an "invalid vptr".
    // A checked call is cached, so the retry timer's calls below are checked without a file.
    asio::steady_timer warm(io, 1ms);
    warm.async_wait([](boost::system::error_code) {});
    io.run_for(20ms);
    const rlimit rl{64, 64};
    if (::setrlimit(RLIMIT_NOFILE, &rl) != 0) ::_exit(3);
    std::vector<int> hog;
    for (int fd; (fd = ::open("/dev/null", O_RDONLY)) >= 0;) hog.push_back(fd);
    if (errno != EMFILE) ::_exit(4);
    if (::write(ready[1], "r", 1) != 1) ::_exit(5);
    io.run_for(600ms);  // the client's connection waits in the backlog; accept fails
    for (int fd : hog) ::close(fd);
    io.run_for(3s);
    ::_exit(0);
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  const auto t0 = std::chrono::steady_clock::now();
  Client client(path);
  ASSERT_TRUE(client.connected());
  client.send_line(R"({"cmd":"status"})");
  EXPECT_EQ(client.read_line(3s), R"({"ok":true})");
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 500ms);  // answered only once fds were free
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

// Over the client cap a new client is still served: the longest-idle client that does not
// subscribe is closed to make room (a flood of idle connections cannot lock out a stop).
TEST(ControlServer, OverTheCapTheLongestIdleClientMakesRoom) {
  asio::io_context io;
  rig::rigd::ControlLimits limits;
  limits.max_clients = 3;
  ControlServer server(io, ok_reply, limits);
  const auto path = socket_path("cap.sock");
  server.listen(path, 0600, "");
  auto pump = [&] { io.run_for(1ms); };
  Client oldest(path), middle(path), subscriber(path);
  for (Client* c : {&oldest, &middle}) {
    c->send_line(R"({"cmd":"status"})");
    ASSERT_EQ(c->read_line(5s, pump), R"({"ok":true})");
    io.run_for(20ms);  // oldest's last request is the oldest
  }
  subscriber.send_line(R"({"cmd":"subscribe"})");
  ASSERT_EQ(subscriber.read_line(5s, pump), R"({"ok":true})");
  io.run_for(20ms);
  Client newcomer(path);
  newcomer.send_line(R"({"cmd":"abort","reason":"flood"})");
  EXPECT_EQ(newcomer.read_line(5s, pump), R"({"ok":true})") << "the newcomer is served";
  EXPECT_EQ(oldest.read_line(2s, pump), "") << "the longest-idle client was closed for it";
  middle.send_line(R"({"cmd":"status"})");
  EXPECT_EQ(middle.read_line(5s, pump), R"({"ok":true})");
  // The next newcomer: middle has just asked, the subscriber waits for events (not idle,
  // never the one to go): the first newcomer is now the longest idle.
  io.run_for(20ms);
  Client second(path);
  second.send_line(R"({"cmd":"status"})");
  EXPECT_EQ(second.read_line(5s, pump), R"({"ok":true})");
  EXPECT_EQ(newcomer.read_line(2s, pump), "");
  EXPECT_EQ(server.subscriber_count(), 1u);
  server.broadcast(R"({"event":"tick"})");
  EXPECT_EQ(subscriber.read_line(5s, pump), R"({"event":"tick"})");
}

// Every slot a subscriber: a newcomer takes the reserved path. It may send one stop-class
// request (abort, stand stop), which is answered; anything else gets the "too many" error;
// either way it is closed after, and one that says nothing within the deadline too.
TEST(ControlServer, WithEverySlotSubscribedANewcomerMayStillStop) {
  asio::io_context io;
  rig::rigd::ControlLimits limits;
  limits.max_clients = 2;
  limits.reserved_deadline = 300ms;
  ControlServer server(io, ok_reply, limits);
  const auto path = socket_path("reserved.sock");
  server.listen(path, 0600, "");
  auto pump = [&] { io.run_for(1ms); };
  Client s1(path), s2(path);
  for (Client* c : {&s1, &s2}) {
    c->send_line(R"({"cmd":"subscribe"})");
    ASSERT_EQ(c->read_line(5s, pump), R"({"ok":true})");
  }
  {
    Client asks_status(path);
    asks_status.send_line(R"({"cmd":"status"})");
    const auto line = asks_status.read_line(5s, pump);
    EXPECT_NE(line.find(R"("ok":false)"), std::string::npos) << line;
    EXPECT_NE(line.find("too many control clients (at most 2)"), std::string::npos) << line;
    EXPECT_NE(line.find("only abort and stand stop"), std::string::npos) << line;
    EXPECT_EQ(asks_status.read_line(5s, pump), "");  // then closed
  }
  for (const char* stop : {R"({"cmd":"abort","reason":"x"})", R"({"cmd":"stand","action":"stop"})"}) {
    Client stops(path);
    stops.send_line(stop);
    EXPECT_EQ(stops.read_line(5s, pump), R"({"ok":true})") << stop;
    EXPECT_EQ(stops.read_line(5s, pump), "") << stop;
  }
  {
    Client silent(path);
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(silent.read_line(5s, pump), "") << "closed at the reserved deadline";
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  }
  EXPECT_EQ(server.subscriber_count(), 2u) << "no subscriber was dropped";
  server.broadcast(R"({"event":"tick"})");
  EXPECT_EQ(s1.read_line(5s, pump), R"({"event":"tick"})");
}

// A client that sends nothing is closed after the idle bound; one that keeps asking, and a
// subscriber that reads its events, are not.
TEST(ControlServer, IdleClientsAreClosedActiveOnesAndReadingSubscribersAreNot) {
  asio::io_context io;
  rig::rigd::ControlLimits limits;
  limits.idle_timeout = 600ms;  // well above one round of the loop below, even under ASan on a loaded machine
  ControlServer server(io, ok_reply, limits);
  const auto path = socket_path("idle.sock");
  server.listen(path, 0600, "");
  auto pump = [&] { io.run_for(1ms); };
  Client idle(path), active(path), subscriber(path);
  subscriber.send_line(R"({"cmd":"subscribe"})");
  ASSERT_EQ(subscriber.read_line(5s, pump), R"({"ok":true})");
  const auto end = std::chrono::steady_clock::now() + 2000ms;
  int answers = 0, events = 0;
  while (std::chrono::steady_clock::now() < end) {
    active.send_line(R"({"cmd":"status"})");
    if (active.read_line(2s, pump) == R"({"ok":true})") ++answers;
    server.broadcast(R"({"event":"tick"})");
    if (subscriber.read_line(2s, pump) == R"({"event":"tick"})") ++events;
    io.run_for(100ms);
  }
  EXPECT_EQ(idle.read_line(100ms, pump), "");  // closed: EOF
  EXPECT_GE(answers, 5);  // ~100 ms a round
  EXPECT_EQ(events, answers);
  EXPECT_EQ(server.subscriber_count(), 1u);
  active.send_line(R"({"cmd":"status"})");
  EXPECT_EQ(active.read_line(2s, pump), R"({"ok":true})");
}

}  // namespace
