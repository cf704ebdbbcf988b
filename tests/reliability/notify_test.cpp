// systemd: rigd started the way systemd starts a Type=notify service with
// a watchdog (NOTIFY_SOCKET pointing at a datagram socket of ours, WATCHDOG_USEC and
// WATCHDOG_PID = rigd's own pid), and every notification recorded with its arrival time:
//   - READY=1 arrives once, and when it does the control socket already serves;
//   - WATCHDOG=1 arrives at about half of WATCHDOG_USEC, from the event loop: while the
//     process is stopped (SIGSTOP: a stalled loop) none arrives;
//   - STOPPING=1 arrives after SIGTERM, and when it does the running trial is already
//     closed (aborted, reason SIGTERM) in the database and the stand stopped.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
constexpr std::int64_t kWatchdogUsec = 400'000;  // -> WATCHDOG=1 every ~200 ms

struct Note {
  std::int64_t t_ns;
  std::string text;
  // What was true when it arrived (checked by the receiver thread at once).
  bool socket_served = false;
  std::string trial_status;
  std::string direction;
};
}  // namespace

class Notify : public RigTest {
 protected:
  void TearDown() override {
    stop_rx_ = true;
    if (rx_.joinable()) rx_.join();
    if (fd_ >= 0) ::close(fd_);
    RigTest::TearDown();
  }
  void bind_notify_socket() {
    notify_path_ = (dir_ / "notify.sock").string();
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, notify_path_.c_str(), sizeof a.sun_path - 1);
    ASSERT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
    timeval tv{0, 50'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    rx_ = std::thread([this] {
      char buf[4096];
      while (!stop_rx_) {
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n <= 0) continue;
        Note note{mono_ns(), std::string(buf, static_cast<std::size_t>(n)), false, {}, {}};
        if (note.text.find("READY=1") != std::string::npos) {
          try {
            cli::ControlClient probe(socket_path_);
            note.socket_served = probe.request({{"cmd", "status"}}).value("ok", false);
          } catch (const std::exception&) {
          }
        }
        if (note.text.find("STOPPING=1") != std::string::npos) {
          if (trial_id_ > 0) note.trial_status = read_counts(db_path_, trial_id_).status;
          note.direction = emu_status().value("direction", "");
        }
        std::lock_guard<std::mutex> l(m_);
        notes_.push_back(note);
      }
    });
  }
  void start_notified_daemon() {
    const std::string cfg = write_daemon_config(kDaemon);
    // WATCHDOG_PID must be rigd's pid: a shell that exec()s rigd keeps its own ($$).
    const std::string cmd = "NOTIFY_SOCKET='" + notify_path_ + "' WATCHDOG_USEC=" + std::to_string(kWatchdogUsec) +
                            " WATCHDOG_PID=$$ exec '" + RIGD_BIN + "' --config '" + cfg + "'";
    rigd_ = std::make_unique<Child>(std::vector<std::string>{"/bin/sh", "-c", cmd}, (dir_ / "rigd.log").string());
    wait_serving();
  }
  std::vector<Note> notes() {
    std::lock_guard<std::mutex> l(m_);
    return notes_;
  }
  std::vector<Note> with(const std::string& what) {
    std::vector<Note> v;
    for (auto& n : notes())
      if (n.text.find(what) != std::string::npos) v.push_back(n);
    return v;
  }
  int fd_ = -1;
  std::string notify_path_;
  std::thread rx_;
  std::atomic<bool> stop_rx_{false};
  std::mutex m_;
  std::vector<Note> notes_;
  std::atomic<std::int64_t> trial_id_{0};
};

TEST_F(Notify, ReadyWatchdogStopping) {
  start_emulator(kEmulator);
  bind_notify_socket();
  const auto spec = add_specimen();
  add_method(short_method());
  start_notified_daemon();
  for (int i = 0; i < 100 && with("READY=1").empty(); ++i) std::this_thread::sleep_for(20ms);
  auto ready = with("READY=1");
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_TRUE(ready[0].socket_served) << "READY=1 before the control socket served";

  // The watchdog, at half the interval.
  std::this_thread::sleep_for(2500ms);
  auto pets = with("WATCHDOG=1");
  ASSERT_GE(pets.size(), 8u);
  std::vector<double> gaps_ms;
  for (std::size_t i = 1; i < pets.size(); ++i) gaps_ms.push_back((pets[i].t_ns - pets[i - 1].t_ns) * 1e-6);
  std::sort(gaps_ms.begin(), gaps_ms.end());
  const double median = gaps_ms[gaps_ms.size() / 2];
  std::printf("watchdog: WATCHDOG_USEC %lld us, %zu pets, median gap %.1f ms, max %.1f ms\n",
              static_cast<long long>(kWatchdogUsec), pets.size(), median, gaps_ms.back());
  EXPECT_NEAR(median, kWatchdogUsec / 2000.0, kWatchdogUsec / 2000.0 * 0.2);
  EXPECT_LT(gaps_ms.back(), kWatchdogUsec / 1000.0);  // never a whole interval without one
  EXPECT_TRUE(with("STOPPING=1").empty());

  // A stalled loop stops petting: nothing while the process is stopped.
  rigd_->signal(SIGSTOP);
  std::this_thread::sleep_for(100ms);
  const std::size_t before_stall = with("WATCHDOG=1").size();
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(with("WATCHDOG=1").size(), before_stall);
  rigd_->signal(SIGCONT);
  std::this_thread::sleep_for(500ms);
  EXPECT_GT(with("WATCHDOG=1").size(), before_stall);

  // SIGTERM mid-trial: STOPPING=1 only once the trial is closed and motion stopped.
  wait_connected();
  cli::ControlClient c(socket_path_);
  c.request({{"cmd", "subscribe"}});
  json r = c.request({{"cmd", "start"}, {"specimen_id", spec}, {"method", "rel-short"}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  trial_id_ = r.value("trial_id", 0L);
  for (int i = 0; i < 100; ++i) {
    auto ev = c.next(100);
    if (ev && ev->value("phase", "") == "penetration") break;
  }
  rigd_->signal(SIGTERM);
  auto code = rigd_->wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0);
  std::this_thread::sleep_for(200ms);
  auto stopping = with("STOPPING=1");
  ASSERT_EQ(stopping.size(), 1u);
  EXPECT_EQ(stopping[0].trial_status, "aborted") << "STOPPING=1 before the trial was closed";
  EXPECT_EQ(stopping[0].direction, "stopped") << "STOPPING=1 with the stand still moving";
  const auto counts = read_counts(db_path_, trial_id_);
  EXPECT_NE(counts.reason.find("SIGTERM"), std::string::npos) << counts.reason;
  EXPECT_GT(counts.force, 0);
  std::printf("notify: READY=1 with the socket serving, %zu WATCHDOG=1, STOPPING=1 with trial %lld %s and the "
              "stand %s\n", with("WATCHDOG=1").size(), static_cast<long long>(trial_id_.load()),
              stopping[0].trial_status.c_str(), stopping[0].direction.c_str());
}

TEST_F(Notify, NoWatchdogForAnotherPid) {
  // WATCHDOG_PID of another process (sd_watchdog_enabled(3)): rigd must not pet.
  bind_notify_socket();
  const std::string cfg = write_daemon_config(kDaemon);
  const std::string cmd = "NOTIFY_SOCKET='" + notify_path_ + "' WATCHDOG_USEC=" + std::to_string(kWatchdogUsec) +
                          " WATCHDOG_PID=1 exec '" + RIGD_BIN + "' --config '" + cfg + "'";
  rigd_ = std::make_unique<Child>(std::vector<std::string>{"/bin/sh", "-c", cmd}, (dir_ / "rigd.log").string());
  wait_serving();
  std::this_thread::sleep_for(1000ms);
  EXPECT_EQ(with("READY=1").size(), 1u);
  EXPECT_TRUE(with("WATCHDOG=1").empty());
}
