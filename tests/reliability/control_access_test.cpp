// The control socket: malformed and oversized messages are refused (and the
// daemon keeps serving everyone else), a client without permission is refused by the
// socket's mode (a forked child that drops to uid nobody), a member of the socket's
// group is let in, and no request starts motion while a trial runs or while the
// instruments are not ready.
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Raw socket: send bytes, read one reply line (empty if none within the timeout).
struct Raw {
  int fd = -1;
  explicit Raw(const std::string& path) {
    fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
  }
  ~Raw() { ::close(fd); }
  void send(const std::string& b) { (void)!::write(fd, b.data(), b.size()); }
  std::string line(int timeout_ms = 3000) {
    std::string out;
    char c;
    timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    while (::read(fd, &c, 1) == 1 && c != '\n') out += c;
    return out;
  }
  bool closed_by_peer(int timeout_ms = 3000) {
    char c;
    timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    const ssize_t n = ::read(fd, &c, 1);
    // EOF, or a reset: the server closed with our unread bytes still queued.
    return n == 0 || (n < 0 && errno == ECONNRESET);
  }
};

// Forks a child that drops to (uid, gid, no supplementary groups) and connects to the
// socket, sends a status request and reads a reply. Returns 0 if it got an "ok" reply,
// else the errno of the failed step (EACCES for a refused connect).
int connect_as(const std::string& path, uid_t uid, gid_t gid) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (setgroups(0, nullptr) != 0 || setgid(gid) != 0 || setuid(uid) != 0) _exit(100);
    int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) _exit(errno & 0x7f);
    const char req[] = "{\"cmd\":\"status\"}\n";
    if (::write(fd, req, sizeof req - 1) != static_cast<ssize_t>(sizeof req - 1)) _exit(101);
    char buf[8192] = {};
    std::size_t got = 0;
    while (got < sizeof buf - 1 && !std::memchr(buf, '\n', got)) {
      const ssize_t n = ::read(fd, buf + got, sizeof buf - 1 - got);
      if (n <= 0) _exit(102);
      got += static_cast<std::size_t>(n);
    }
    _exit(std::strstr(buf, "\"ok\":true") ? 0 : 103);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 200;
}
}  // namespace

class ControlAccess : public RigTest {};

TEST_F(ControlAccess, MalformedAndOversizedMessagesAreRefusedAndTheDaemonServesOn) {
  start_emulator(kEmulator);
  start_daemon(kDaemon);
  int refused = 0;
  {
    Raw r(socket_path_);
    const std::vector<std::string> bad = {
        "not json\n", "{\"cmd\":\n", "[1,2,3]\n", "{\"cmd\":42}\n", "{\"cmd\":\"launch\"}\n",
        "{\"cmd\":\"start\"}\n", "{\"cmd\":\"start\",\"specimen_id\":\"1\",\"method\":\"x\"}\n",
        "{\"cmd\":\"start\",\"specimen_id\":-4,\"method\":\"x\"}\n", "{\"cmd\":\"abort\",\"reason\":{}}\n",
        std::string("{\"cmd\":\"st\0atus\"}\n", 18), std::string("\xff\xfe\x00\x01\n", 5), "\n", "{}\n",
        // Multi-byte UTF-8 cut by the daemon's length limits must not make an invalid reply.
        "{\"cmd\":\"" + std::string(39, 'x') + "\u00e9\u00e9\"}\n",
        "{\"cmd\":\"\xc3\"}\n", "{\"cmd\":\"\xed\xa0\x80\"}\n"};
    for (const auto& b : bad) {
      r.send(b);
      json j = json::parse(r.line(), nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << "no JSON reply to message " << refused;
      EXPECT_FALSE(j.value("ok", true)) << refused;
      EXPECT_FALSE(j.value("error", "").empty()) << refused;
      ++refused;
    }
    // The same connection still works after all that.
    r.send("{\"cmd\":\"status\"}\n");
    EXPECT_TRUE(json::parse(r.line()).value("ok", false));
  }
  {
    // Oversized: 64 KiB without a newline. An error reply, then the connection closes.
    Raw r(socket_path_);
    r.send(std::string(64 * 1024, 'a'));
    json j = json::parse(r.line(), nullptr, false);
    ASSERT_FALSE(j.is_discarded());
    EXPECT_FALSE(j.value("ok", true));
    EXPECT_NE(j.value("error", "").find("bytes"), std::string::npos) << j.dump();
    EXPECT_TRUE(r.closed_by_peer());
    ++refused;
  }
  {
    // A line just over the limit, with its newline.
    Raw r(socket_path_);
    r.send("{\"cmd\":\"status\",\"pad\":\"" + std::string(4100, 'p') + "\"}\n");
    json j = json::parse(r.line(), nullptr, false);
    ASSERT_FALSE(j.is_discarded());
    EXPECT_FALSE(j.value("ok", true)) << j.dump();
    ++refused;
  }
  {
    // Many clients at once that connect and say nothing, one that never reads its
    // events: the daemon still answers a normal client promptly.
    std::vector<std::unique_ptr<Raw>> idle;
    for (int i = 0; i < 100; ++i) idle.push_back(std::make_unique<Raw>(socket_path_));
    Raw sub(socket_path_);
    sub.send("{\"cmd\":\"subscribe\"}\n");
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(status().value("ok", false));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  }
  EXPECT_TRUE(rigd_->running());
  std::printf("control socket: %d malformed/oversized messages refused, daemon serving\n", refused);
}

TEST_F(ControlAccess, SocketModeDecidesWhoMayConnect) {
  if (geteuid() != 0) RIG_SKIP_OR_FAIL() << "needs root to fork a client of another uid";
  // The test directory is 0700 from mkdtemp: open it up so the socket's own mode decides.
  std::filesystem::permissions(dir_.path(), std::filesystem::perms(0755));
  start_emulator(kEmulator);
  start_daemon(kDaemon);  // [control] socket_mode default 0660: owner and group
  struct stat st {};
  ASSERT_EQ(::stat(socket_path_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0660u);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  // nobody:nogroup: not the owner, not in the group -> connect() fails with EACCES.
  EXPECT_EQ(connect_as(socket_path_, kNobodyUid, kNogroupGid), EACCES);
  // nobody but with the socket's group: the group may control the rig.
  EXPECT_EQ(connect_as(socket_path_, kNobodyUid, st.st_gid), 0);
  // The owner, of course.
  EXPECT_EQ(connect_as(socket_path_, st.st_uid, st.st_gid), 0);
  EXPECT_TRUE(rigd_->running());
}

TEST_F(ControlAccess, OwnerOnlySocketRefusesTheGroupToo) {
  if (geteuid() != 0) RIG_SKIP_OR_FAIL() << "needs root to fork a client of another uid";
  std::filesystem::permissions(dir_.path(), std::filesystem::perms(0755));
  start_emulator(kEmulator);
  // [control] is written by the fixture; a second table would be a TOML error, so give
  // the mode through a config of our own.
  const auto cfg = dir_ / "rigd-0600.toml";
  std::ofstream(cfg) << "[storage]\ndatabase = \"" << db_path_ << "\"\nrecovery_dir = \"" << (dir_ / "recovery").string()
                     << "\"\n[control]\nsocket = \"" << socket_path_ << "\"\nsocket_mode = \"0600\"\n" << kDaemon;
  rigd_ = std::make_unique<Child>(std::vector<std::string>{RIGD_BIN, "--config", cfg.string()}, (dir_ / "rigd.log").string());
  wait_serving();
  struct stat st {};
  ASSERT_EQ(::stat(socket_path_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(connect_as(socket_path_, kNobodyUid, st.st_gid), EACCES);
  EXPECT_EQ(connect_as(socket_path_, st.st_uid, st.st_gid), 0);
}

TEST_F(ControlAccess, NoStartWhileATrialRunsOrTheInstrumentsAreNotReady) {
  start_emulator(std::string(kEmulator));
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());
  int refusals = 0;
  // Instruments not ready: the stand unplugged, then the indicator.
  ASSERT_EQ(emu("unplug stand"), "ok");
  for (int i = 0; i < 40 && status()["stand"].value("connected", true); ++i) std::this_thread::sleep_for(50ms);
  json r = start(spec, "rel-short");
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  EXPECT_NE(r.value("error", "").find("stand"), std::string::npos) << r.dump();
  ++refusals;
  ASSERT_EQ(emu("replug stand"), "ok");
  ASSERT_EQ(emu("unplug indicator"), "ok");
  for (int i = 0; i < 40 && status()["indicator"].value("connected", true); ++i) std::this_thread::sleep_for(50ms);
  r = start(spec, "rel-short");
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  EXPECT_NE(r.value("error", "").find("indicator"), std::string::npos) << r.dump();
  ++refusals;
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  ASSERT_EQ(emu("replug indicator"), "ok");
  wait_connected();
  // The stand answers nothing (mute): not ready either.
  ASSERT_EQ(emu("stand-mute on"), "ok");
  std::this_thread::sleep_for(1500ms);
  r = start(spec, "rel-short");
  EXPECT_FALSE(r.value("ok", true)) << r.dump();
  ++refusals;
  ASSERT_EQ(emu("stand-mute off"), "ok");
  wait_connected();
  std::this_thread::sleep_for(300ms);

  // A trial runs: every further start is refused and the trial is unaffected.
  cli::ControlClient c(socket_path_);
  c.request({{"cmd", "subscribe"}});
  r = c.request({{"cmd", "start"}, {"specimen_id", spec}, {"method", "rel-short"}});
  ASSERT_TRUE(r.value("ok", false)) << r.dump();
  const auto id = r.value("trial_id", 0L);
  for (int i = 0; i < 5; ++i) {
    json again = start(spec, "rel-short");
    EXPECT_FALSE(again.value("ok", true)) << again.dump();
    EXPECT_NE(again.value("error", "").find("is running"), std::string::npos) << again.dump();
    ++refusals;
    std::this_thread::sleep_for(100ms);
  }
  json fin;
  for (int i = 0; i < 200; ++i) {
    auto ev = c.next(200);
    if (ev && ev->value("event", "") == "finished") {
      fin = *ev;
      break;
    }
  }
  EXPECT_EQ(fin.value("trial_id", 0L), id);
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  // Unknown method or specimen: refused, nothing moves.
  EXPECT_FALSE(start(spec, "no-such-method").value("ok", true));
  EXPECT_FALSE(start(spec + 1000, "rel-short").value("ok", true));
  refusals += 2;
  EXPECT_EQ(emu_status().value("direction", ""), "stopped");
  std::printf("control: %d start requests refused (instruments not ready, trial running, unknown names)\n", refusals);
}
