// The record names the caller: a trial started and aborted by a control client of another
// uid (a forked child that drops to nobody, root only) is stored with that client's uid and
// passwd name - in the trial and in the audit log - whatever operator name it sent. One
// started and aborted from the browser view with anna's token is stored as "anna (web)"
// (the token's user and the transport, no uid), not as rigd's own user, and `rig audit`
// and `rig trials` show it.
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "reliability.hpp"
#include "web_client.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// In a forked child (only async-signal-safe calls and plain syscalls): drop to uid/gid,
// connect, send each request line and read its reply; exit 0 if every reply says ok.
std::string run_rig(const std::string& args) {
  std::string out;
#ifdef RIG_BIN
  const std::string cmd = std::string("'") + RIG_BIN + "' " + args + " 2>&1";
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    while (fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
#endif
  return out;
}

int requests_as(const std::string& path, uid_t uid, gid_t gid, const std::vector<std::string>& requests) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (setgroups(0, nullptr) != 0 || setgid(gid) != 0 || setuid(uid) != 0) _exit(10);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) _exit(11);
    for (const auto& r : requests) {
      if (::write(fd, r.data(), r.size()) != static_cast<ssize_t>(r.size())) _exit(12);
      char buf[4096];
      std::size_t n = 0;
      char c;
      while (n < sizeof buf - 1 && ::read(fd, &c, 1) == 1 && c != '\n') buf[n++] = c;
      buf[n] = 0;
      if (!std::strstr(buf, "\"ok\":true")) _exit(13);
      ::usleep(300'000);  // let the trial get going before the next request
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

class CallerIdentity : public RigTest {};

TEST_F(CallerIdentity, AStartAndAbortByAnotherUidStoreThatUidAndItsName) {
  if (geteuid() != 0) RIG_SKIP_OR_FAIL() << "needs root to fork a client of another uid";
  std::filesystem::permissions(dir_.path(), std::filesystem::perms(0755));
  start_emulator(kEmulator);
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());
  struct stat st {};
  ASSERT_EQ(::stat(socket_path_.c_str(), &st), 0);
  // nobody, with the socket's group (socket_mode 0660 lets the group control the rig).
  const std::string start = json{{"cmd", "start"}, {"specimen_id", spec}, {"method", "rel-short"},
                                 {"operator", "claimed-name"}}.dump() + "\n";
  const std::string abort = json{{"cmd", "abort"}, {"reason", "operator"}}.dump() + "\n";
  ASSERT_EQ(requests_as(socket_path_, kNobodyUid, st.st_gid, {start, abort}), 0);
  for (int i = 0; i < 50 && status().value("state", "") != "idle"; ++i) std::this_thread::sleep_for(100ms);

  auto store = open_store();
  const auto trials = store->list_trials();
  ASSERT_EQ(trials.size(), 1u);
  for (int i = 0; i < 50 && store->trial(trials[0].id)->status == db::TrialStatus::running; ++i)
    std::this_thread::sleep_for(100ms);
  const auto t = *store->trial(trials[0].id);
  EXPECT_EQ(t.caller.uid, 65534);
  EXPECT_EQ(t.caller.user, "nobody");
  EXPECT_EQ(t.operator_name, "claimed-name") << "the typed name is kept, as extra";
  EXPECT_EQ(t.status, db::TrialStatus::aborted);
  int started = 0, aborted = 0;
  for (const auto& a : store->audit_log()) {
    if (a.trial_id != t.id) continue;
    if (a.action == "trial.started") {
      ++started;
      EXPECT_EQ(a.caller.uid, 65534);
      EXPECT_EQ(a.caller.user, "nobody");
    }
    if (a.action == "trial.aborted") {
      ++aborted;
      EXPECT_EQ(a.caller.uid, 65534) << "the abort came from nobody";
      EXPECT_EQ(a.caller.user, "nobody");
    }
  }
  EXPECT_EQ(started, 1);
  EXPECT_EQ(aborted, 1);
#ifdef RIG_BIN
  // rig trials --json shows it where it shows the operator.
  const std::string cmd = std::string("'") + RIG_BIN + "' --db '" + db_path_ + "' trials --json 2>&1";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    while (fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  EXPECT_NE(out.find("\"caller_user\": \"nobody\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"caller_uid\": 65534"), std::string::npos) << out;
#endif
}

TEST_F(CallerIdentity, AWebStartAndAbortStoreTheTokensUserAndTheTransport) {
  const std::string token = "anna-token-0123456789";
  start_emulator(kEmulator);
  start_daemon(std::string(kDaemon) + "[web]\nenabled = true\nlisten = \"127.0.0.1:0\"\n" +
               "control_tokens = [{user = \"anna\", token = \"" + token + "\"}]\n");
  wait_connected();
  const int port = web_port(dir_ / "rigd.log");
  ASSERT_GT(port, 0);
  const auto spec = add_specimen();
  add_method(short_method());
  const auto started = http_request(port, "POST", "/api/start", token,
                                    json{{"specimen_id", spec}, {"method", "rel-short"}}.dump());
  ASSERT_EQ(http_status(started), 200) << started;
  std::this_thread::sleep_for(300ms);
  const auto aborted = http_request(port, "POST", "/api/abort", token, R"({"reason":"operator"})");
  ASSERT_EQ(http_status(aborted), 200) << aborted;
  for (int i = 0; i < 50 && status().value("state", "") != "idle"; ++i) std::this_thread::sleep_for(100ms);

  auto store = open_store();
  const auto trials = store->list_trials();
  ASSERT_EQ(trials.size(), 1u);
  const auto t = *store->trial(trials[0].id);
  EXPECT_EQ(t.status, db::TrialStatus::aborted);
  EXPECT_EQ(t.caller.user, "anna (web)") << "not rigd's own user (" << db::this_process_caller().user << ")";
  EXPECT_EQ(t.caller.uid, -1) << "no uid: the kernel names none for a browser";
  EXPECT_EQ(t.operator_name, "anna");
  int web_entries = 0;
  for (const auto& a : store->audit_log()) {
    if (a.trial_id != t.id || (a.action != "trial.started" && a.action != "trial.aborted")) continue;
    ++web_entries;
    EXPECT_EQ(a.caller.user, "anna (web)") << a.action;
    EXPECT_EQ(a.caller.uid, -1) << a.action;
  }
  EXPECT_EQ(web_entries, 2);
#ifdef RIG_BIN
  const std::string audit = run_rig("--db '" + db_path_ + "' audit");
  EXPECT_NE(audit.find("anna (web)  trial.started"), std::string::npos) << audit;
  EXPECT_NE(audit.find("anna (web)  trial.aborted"), std::string::npos) << audit;
  const std::string listed = run_rig("--db '" + db_path_ + "' trials --json");
  EXPECT_NE(listed.find("\"caller_user\": \"anna (web)\""), std::string::npos) << listed;
  EXPECT_NE(listed.find("\"caller_uid\": null"), std::string::npos) << listed;
  std::printf("rig audit:\n%s", audit.c_str());
#endif
}
