// A stop is never refused: with rigd's control socket flooded to its client limit (128
// idle connections, what any member of the socket's group can open) and the browser
// view flooded to its connection limit (64 idle connections), `rig abort` during a trial,
// `rig stand stop` during a jog and the page's Abort (POST /api/abort with a token) each
// stop the emulated stand within 1 s - measured from the request to the emulator
// reporting the stand stopped - with a busy-looping process beside the test. The
// latencies are printed. (control_server.hpp, web_server.hpp: the longest idle makes
// room, and a reserved path for a stop when nothing is idle.)
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "reliability.hpp"
#include "web_client.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

constexpr const char* kToken = "flood-test-token-0123456789";
constexpr int kControlClientLimit = 128;  // ControlLimits::max_clients
constexpr int kWebConnectionLimit = 64;   // WebLimits::max_connections

// Connections that connect and say nothing, as the flood of the hostile user.
struct Flood {
  std::vector<int> fds;
  ~Flood() {
    for (int fd : fds) ::close(fd);
  }
  void control(const std::string& path, int n) {
    for (int i = 0; i < n; ++i) {
      const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un a{};
      a.sun_family = AF_UNIX;
      path.copy(a.sun_path, sizeof a.sun_path - 1);
      ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "control flood client " << i;
      fds.push_back(fd);
    }
  }
  void web(int port, int n) {
    for (int i = 0; i < n; ++i) {
      const int fd = tcp_connect(port);
      ASSERT_GE(fd, 0) << "web flood client " << i;
      fds.push_back(fd);
    }
  }
};

}  // namespace

class StopUnderFlood : public RigTest {
 protected:
  // A CPU-bound process beside the test for its whole length: rigd, the emulator and the
  // clients share the CPU with it, as on a busy lab PC.
  void SetUp() override {
    RigTest::SetUp();
    load_ = fork();
    if (load_ == 0) {
      for (volatile unsigned long spin = 0;; spin = spin + 1) {
      }
    }
  }
  void TearDown() override {
    if (load_ > 0) {
      ::kill(load_, SIGKILL);
      ::waitpid(load_, nullptr, 0);
    }
    RigTest::TearDown();
  }

  void bring_up() {
    start_emulator(kEmulator);
    start_daemon(std::string(kDaemon) + "[web]\nenabled = true\nlisten = \"127.0.0.1:0\"\n" +
                 "control_tokens = [{user = \"anna\", token = \"" + kToken + "\"}]\n");
    wait_connected();
    port_ = web_port(dir_ / "rigd.log");
    ASSERT_GT(port_, 0) << "no web port in rigd.log";
    spec_ = add_specimen();
    add_method(short_method());
  }

  // Both servers filled to their limits with idle connections. Before the fix the next
  // control client read "too many control clients (at most 128)" and the next web
  // connection was closed unanswered.
  void flood_both() {
    flood_.control(socket_path_, kControlClientLimit);
    flood_.web(port_, kWebConnectionLimit);
    std::this_thread::sleep_for(300ms);  // rigd accepts them all before the stop comes
  }

  // A trial in its approach: the soil 30 mm below (6 s at 300 mm/min), the stand moving.
  // The caller's client follows it (subscribed before the flood, as `rig run` is).
  std::int64_t trial_in_approach(cli::ControlClient& follower) {
    EXPECT_EQ(emu("set surface-mm " + std::to_string(emu_status().value("absolute_travel_mm", 0.0) - 30.0)), "ok");
    follower.request({{"cmd", "subscribe"}});
    const json r = follower.request({{"cmd", "start"}, {"specimen_id", spec_}, {"method", "rel-short"}});
    EXPECT_TRUE(r.value("ok", false)) << r.dump();
    wait_moving("down");
    return r.value("trial_id", 0L);
  }

  void wait_moving(const std::string& direction) {
    for (int i = 0; i < 200 && emu_status().value("direction", "") != direction; ++i) std::this_thread::sleep_for(20ms);
    ASSERT_EQ(emu_status().value("direction", ""), direction);
  }

  // Milliseconds from t0 until the emulated stand reports itself stopped (5 s at most).
  static double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  double ms_until_stopped(std::chrono::steady_clock::time_point t0) {
    while (ms_since(t0) < 5000) {
      if (emu_status().value("direction", "") == "stopped") return ms_since(t0);
      std::this_thread::sleep_for(5ms);
    }
    return ms_since(t0);
  }

  int port_ = 0;
  db::Id spec_ = 0;
  pid_t load_ = -1;
  Flood flood_;
};

TEST_F(StopUnderFlood, RigAbortDuringATrialStopsTheStandWithinASecond) {
  bring_up();
  cli::ControlClient follower(socket_path_);
  const auto id = trial_in_approach(follower);
  flood_both();
  const auto t0 = std::chrono::steady_clock::now();
  Child abort({RIG_BIN, "--socket", socket_path_, "abort"}, (dir_ / "rig-abort.log").string());
  const double ms = ms_until_stopped(t0);
  const auto said = abort.read_line(5s);
  EXPECT_EQ(abort.wait(5s), 0) << test::read_file(dir_ / "rig-abort.log");
  EXPECT_EQ(said.value_or(""), "trial " + std::to_string(id) + " aborted");
  std::printf("flooded (128 control + 64 web idle connections, a busy loop beside): rig abort during a trial "
              "stopped the stand in %.0f ms\n", ms);
  EXPECT_LT(ms, 1000.0);
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
}

TEST_F(StopUnderFlood, RigStandStopDuringAJogStopsTheStandWithinASecond) {
  bring_up();
  // 15 mm up at 100 mm/min: 9 s unless stopped. `rig stand jog` subscribes to wait for the end.
  Child jog({RIG_BIN, "--socket", socket_path_, "stand", "jog", "--mm", "15", "--speed", "100"},
            (dir_ / "rig-jog.log").string());
  wait_moving("up");
  flood_both();
  const auto t0 = std::chrono::steady_clock::now();
  Child stop({RIG_BIN, "--socket", socket_path_, "stand", "stop"}, (dir_ / "rig-stop.log").string());
  const double ms = ms_until_stopped(t0);
  EXPECT_EQ(stop.wait(5s), 0) << test::read_file(dir_ / "rig-stop.log");
  std::printf("flooded (128 control + 64 web idle connections, a busy loop beside): rig stand stop during a jog "
              "stopped the stand in %.0f ms\n", ms);
  EXPECT_LT(ms, 1000.0);
  // The jog's own client, subscribed, was kept: it reports the motion's end (not reached).
  EXPECT_NE(jog.wait(5s).value_or(-1), 0);
  EXPECT_NE(test::read_file(dir_ / "rig-jog.log").find("did not reach"), std::string::npos)
      << test::read_file(dir_ / "rig-jog.log");
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
}

TEST_F(StopUnderFlood, TheWebAbortDuringATrialStopsTheStandWithinASecond) {
  bring_up();
  cli::ControlClient follower(socket_path_);
  const auto id = trial_in_approach(follower);
  flood_both();
  const auto t0 = std::chrono::steady_clock::now();
  // What the page's Abort button sends (web/static/rig.js), with anna's token.
  const std::string reply = http_request(port_, "POST", "/api/abort", kToken, R"({"reason":"aborted from the web page"})");
  const double ms = ms_until_stopped(t0);
  EXPECT_EQ(http_status(reply), 200) << reply;
  EXPECT_NE(http_body(reply).find("\"trial_id\":" + std::to_string(id)), std::string::npos) << reply;
  std::printf("flooded (128 control + 64 web idle connections, a busy loop beside): the web Abort during a trial "
              "stopped the stand in %.0f ms\n", ms);
  EXPECT_LT(ms, 1000.0);
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
}
