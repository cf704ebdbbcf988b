// Who may write the database: only rigd's user. The file, its -wal and -shm are 0640
// (group read); a member of the group (a forked child that drops to uid nobody with the
// file's group, as a technician in group soilrig) reads with `rig trials`, while rigd runs
// and after it stopped (persistent WAL), but cannot open it read-write: no dropped
// append-only trigger, no deleted sample, and `rig specimen add` says "read-only: ...
// (permission ...)", not "corrupt".
#include <grp.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <vector>

#include "reliability.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

// Runs argv in a child that drops to (uid, gid, no supplementary groups) first.
Outcome run_as(uid_t uid, gid_t gid, const std::vector<std::string>& argv) {
  int p[2];
  if (::pipe(p) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(p[1], 1);
    ::dup2(p[1], 2);
    ::close(p[0]);
    ::close(p[1]);
    if (setgroups(0, nullptr) != 0 || setgid(gid) != 0 || setuid(uid) != 0) _exit(100);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    _exit(127);
  }
  ::close(p[1]);
  Outcome r;
  char buf[4096];
  for (ssize_t n; (n = ::read(p[0], buf, sizeof buf)) > 0;) r.output.append(buf, static_cast<std::size_t>(n));
  ::close(p[0]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 200;
  return r;
}

unsigned mode_of(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0;
}

// `rig trials --json` lists the trial.
bool lists_trial(const std::string& out, std::int64_t id) {
  const json j = json::parse(out, nullptr, false);
  if (!j.is_array()) return false;
  for (const auto& t : j)
    if (t.value("id", 0L) == id) return true;
  return false;
}

std::int64_t count(const std::string& db, const std::string& sql) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  return d.execAndGet(sql).getInt64();
}
}  // namespace

class DatabaseAccess : public RigTest {};

TEST_F(DatabaseAccess, TheGroupReadsButCannotRewriteHistory) {
  if (geteuid() != 0) RIG_SKIP_OR_FAIL() << "needs root to fork a reader of another uid";
#ifndef RIG_BIN
  RIG_SKIP_OR_FAIL() << "the rig executable is not built";
#else
  // The test directory is 0700 from mkdtemp: 0750 as StateDirectoryMode=0750 makes
  // /var/lib/soilrig (the group may enter and read, not create files).
  std::filesystem::permissions(dir_.path(), std::filesystem::perms(0750));
  start_emulator(kEmulator);
  start_daemon(kDaemon);
  wait_connected();
  const auto spec = add_specimen();
  add_method(short_method());
  const json fin = start_and_follow(spec, "rel-short", {}, 60s);
  ASSERT_EQ(fin.value("status", ""), "completed") << fin.dump();
  const std::int64_t id = fin.value("trial_id", 0L);
  const auto trial = std::to_string(id);

  for (const auto& f : {db_path_, db_path_ + "-wal", db_path_ + "-shm"})
    EXPECT_EQ(mode_of(f), 0640u) << f << ": only the owner writes, the group reads";
  struct stat st {};
  ASSERT_EQ(::stat(db_path_.c_str(), &st), 0);
  const gid_t group = st.st_gid;  // a technician: not the owner, in the file's group
  // The technician runs an installed `rig` (/usr/local/bin): a copy in a folder anyone may
  // enter, not the build tree's, which may sit under a 0700 folder (a CI clone in mktemp -d).
  TempDir bin{"rig-bin"};
  std::filesystem::permissions(bin.path(), std::filesystem::perms(0755));
  const std::string rig = (bin / "rig").string();
  std::filesystem::copy_file(RIG_BIN, rig);
  std::filesystem::permissions(rig, std::filesystem::perms(0755));

  // Reads: `rig trials` and `rig show` while rigd writes.
  Outcome r = run_as(kNobodyUid, group, {rig, "--db", db_path_, "trials", "--json"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(lists_trial(r.output, id)) << r.output;
  r = run_as(kNobodyUid, group, {rig, "--db", db_path_, "show", trial});
  EXPECT_EQ(r.code, 0) << r.output;

  // Writes: none, however tried.
  const auto force_before = count(db_path_, "SELECT count(*) FROM force_samples");
  ASSERT_GT(force_before, 0);
  r = run_as(kNobodyUid, group,
             {"sqlite3", "-bail", db_path_, "DROP TRIGGER force_samples_no_delete; DELETE FROM force_samples;"});
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("readonly"), std::string::npos) << r.output;
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM sqlite_schema WHERE type = 'trigger' AND name = 'force_samples_no_delete'"), 1);
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM force_samples"), force_before);
  r = run_as(kNobodyUid, group, {rig, "--db", db_path_, "specimen", "add", "--from-reference", "sandy loam", "--water", "20"});
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("read-only: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(permission"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("corrupt"), std::string::npos) << r.output;
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM specimens"), 1);
  // The corrections are admin actions too: the same refusal, nothing appended.
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{rig, "--db", db_path_, "trial", "exclude", trial, "--reason", "slipped"},
        std::vector<std::string>{rig, "--db", db_path_, "specimen", "edit", std::to_string(spec), "--height", "40"}}) {
    r = run_as(kNobodyUid, group, cmd);
    EXPECT_EQ(r.code, 1) << cmd[3] << ": " << r.output;
    EXPECT_NE(r.output.find("read-only: "), std::string::npos) << r.output;
  }
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM trial_exclusions"), 0);
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM specimens"), 1);
  EXPECT_EQ(count(db_path_, "SELECT count(*) FROM audit_log WHERE action IN ('specimen.edited', 'specimen.superseded')"), 0);

  // rigd stopped: its -wal/-shm stay (persistent WAL), so the group still reads.
  stop_daemon(SIGTERM);
  EXPECT_TRUE(std::filesystem::exists(db_path_ + "-shm"));
  r = run_as(kNobodyUid, group, {rig, "--db", db_path_, "trials", "--json"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(lists_trial(r.output, id)) << r.output;

  // Others (not in the group) read nothing.
  r = run_as(kNobodyUid, kNogroupGid, {rig, "--db", db_path_, "trials"});
  EXPECT_EQ(r.code, 1) << r.output;
#endif
}
