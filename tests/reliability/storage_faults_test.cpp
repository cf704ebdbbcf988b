// Storage faults, on the real daemon:
//   - the database's filesystem fills up mid-trial (a 3 MiB tmpfs, filled by another
//     file: a real ENOSPC -> SQLITE_FULL);
//   - the database reaches its page limit mid-trial (PRAGMA max_page_count lowered to
//     the current size through rigd's fault injection: SQLITE_FULL without root);
//   - the database turns read-only mid-trial (PRAGMA query_only through rigd's fault
//     injection: SQLITE_READONLY; a real read-only remount cannot be done under a file
//     open for writing, and in WAL mode SQLite keeps writing to a moved file);
// In both: motion stops, the trial aborts with a reason naming the storage failure, rigd
// stays up and `status` says the storage is failing, the records that could not be
// written go to a recovery file, and once the database accepts writes again every
// sample rigd received is committed: nothing is dropped silently.
// And at start-up: a corrupt database, one of a newer schema and a socket group that does
// not exist are refused with a message saying which and what to do, after the stand was
// told to stop.
#include <fcntl.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

#include "reliability.hpp"
#include "rig/test/files.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::size_t lines_in_dir(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path());
    std::string l;
    while (std::getline(in, l)) ++n;
  }
  return n;
}
}  // namespace

class StorageFault : public RigTest {
 protected:
  // rigd's fault injection (control command "inject", tools/rigd/daemon.cpp) is on only
  // with this in its environment.
  void SetUp() override {
    RigTest::SetUp();
    setenv("RIGD_FAULT_INJECTION", "1", 1);
  }
  void inject(const std::string& what) {
    cli::ControlClient c(socket_path_);
    json r = c.request({{"cmd", "inject"}, {"storage", what}});
    ASSERT_TRUE(r.value("ok", false)) << r.dump();
  }
  void TearDown() override {
    unsetenv("RIGD_FAULT_INJECTION");
    rigd_.reset();
    if (!mount_.empty()) umount2(mount_.c_str(), MNT_DETACH);
    RigTest::TearDown();
  }
  // Runs a trial, calls break_storage() at the start of penetration, expects the abort;
  // then repair() and checks that everything received was committed.
  void run(const std::function<void()>& break_storage, const std::function<void()>& repair,
           const std::string& reason_part) {
    start_emulator(kEmulator);
    start_daemon(kDaemon);
    wait_connected();
    const auto spec = add_specimen();
    add_method(short_method());
    json status_while_failing;
    json fin = start_and_follow(spec, "rel-short", [&](const json& ev) {
      if (ev.value("event", "") == "phase" && ev.value("phase", "") == "penetration") break_storage();
    }, 60s);
    EXPECT_EQ(fin.value("status", ""), "aborted") << fin.dump();
    EXPECT_NE(fin.value("reason", "").find("storage failure"), std::string::npos) << fin.dump();
    EXPECT_NE(fin.value("reason", "").find(reason_part), std::string::npos) << fin.dump();
    const std::int64_t id = fin.value("trial_id", 0L);
    const std::int64_t received_force = fin.value("force_samples", 0L);
    const std::int64_t received_position = fin.value("position_samples", 0L);
    EXPECT_GT(received_force, 0);

    // Motion stopped, daemon up, status says so.
    auto a = emu_status();
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(emu_status().value("direction", ""), "stopped");
    EXPECT_NEAR(a.value("absolute_travel_mm", 0.0), emu_status().value("absolute_travel_mm", 1.0), 1e-6);
    EXPECT_TRUE(rigd_->running());
    json st = status();
    EXPECT_FALSE(st["storage"].value("ok", true)) << st.dump();
    EXPECT_FALSE(st["storage"].value("error", "").empty()) << st.dump();
    EXPECT_GT(st["storage"].value("pending", 0), 0) << st.dump();
    EXPECT_EQ(st.value("state", ""), "idle") << st.dump();
#ifdef RIG_BIN
    // What the technician sees: `rig status` (RIG_SOCKET points it at this rigd).
    {
      const std::string cmd = "RIG_SOCKET='" + socket_path_ + "' '" + RIG_BIN + "' status 2>&1";
      std::string out;
      if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[512];
        while (fgets(buf, sizeof buf, p)) out += buf;
        pclose(p);
      }
      EXPECT_NE(out.find("storage    FAILING: "), std::string::npos) << out;
      std::printf("rig status while failing:\n%s", out.c_str());
    }
#endif
    // A new trial is refused while the database does not accept writes.
    json again = start(spec, "rel-short");
    EXPECT_FALSE(again.value("ok", true)) << again.dump();
    EXPECT_NE(again.value("error", "").find("database"), std::string::npos) << again.dump();
    // The recovery file holds what could not be written.
    const std::size_t recovered = lines_in_dir(dir_ / "recovery");
    EXPECT_GT(recovered, 0u);
    std::printf("storage fault (%s): %lld force + %lld position samples received, %zu record(s) in the recovery "
                "file, status: %s\n", reason_part.c_str(), static_cast<long long>(received_force),
                static_cast<long long>(received_position), recovered, st["storage"].dump().c_str());

    repair();
    // The writer retries: everything received is committed, and the abort with it.
    Counts c;
    for (int i = 0; i < 100; ++i) {
      c = read_counts(db_path_, id);
      if (c.status == "aborted" && c.force == received_force) break;
      std::this_thread::sleep_for(100ms);
    }
    EXPECT_EQ(c.force, received_force);
    EXPECT_EQ(c.position, received_position);
    EXPECT_EQ(c.status, "aborted");
    EXPECT_NE(c.reason.find("storage failure"), std::string::npos) << c.reason;
    EXPECT_EQ(integrity_check(db_path_), "ok");
    for (int i = 0; i < 20 && !status()["storage"].value("ok", false); ++i) std::this_thread::sleep_for(100ms);
    EXPECT_TRUE(status()["storage"].value("ok", false)) << status().dump();
    // And the rig works again.
    json next = start_and_follow(spec, "rel-short", {}, 60s);
    EXPECT_EQ(next.value("status", ""), "completed") << next.dump();
  }
  std::string mount_;
};

TEST_F(StorageFault, DiskFullMidTrial) {
  const fs::path mnt = dir_ / "small";
  fs::create_directories(mnt);
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=3m,mode=0755") != 0) {
    // No CAP_SYS_ADMIN here. The page limit (PageLimitReachedMidTrial) is a different
    // fault (SQLite's own SQLITE_FULL, no ENOSPC from the filesystem): no stand-in.
    RIG_SKIP_OR_FAIL() << "disk full needs CAP_SYS_ADMIN to mount a tmpfs: " << std::strerror(errno);
  }
  mount_ = mnt.string();
  db_path_ = (mnt / "soilrig.db").string();
  const fs::path filler = mnt / "filler";
  run(
      [&] {
        int fd = ::open(filler.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        std::string block(64 * 1024, 'x');
        while (::write(fd, block.data(), block.size()) > 0) {
        }
        while (::write(fd, block.data(), 1) > 0) {
        }
        ::close(fd);
      },
      [&] { fs::remove(filler); }, "full");
}

TEST_F(StorageFault, PageLimitReachedMidTrial) {
  run([&] { inject("full"); }, [&] { inject("clear"); }, "full");
}

TEST_F(StorageFault, DatabaseTurnsReadOnlyMidTrial) {
  run([&] { inject("readonly"); }, [&] { inject("clear"); }, "readonly");
}

class StartupRefusal : public RigTest {
 protected:
  // rigd must exit (code 2) at start-up, having stopped the stand a crashed daemon left
  // moving (the emulated crosshead is driving down when rigd starts); returns its log.
  // `control_keys` go into the [control] table.
  std::string expect_refused(const std::string& control_keys = "") {
    start_emulator(kEmulator);
    EXPECT_EQ(emu("move down"), "ok");
    const auto cfg = write_daemon_config(kDaemon);
    if (!control_keys.empty()) {
      std::string text = read_file(cfg);
      text.insert(text.find("[control]\n") + 10, control_keys);
      std::ofstream(cfg) << text;
    }
    rigd_ = std::make_unique<Child>(std::vector<std::string>{RIGD_BIN, "--config", cfg}, (dir_ / "rigd.log").string());
    auto code = rigd_->wait(15s);
    EXPECT_TRUE(code) << "rigd did not exit";
    if (code) { EXPECT_EQ(*code, 2); }
    rigd_.reset();
    EXPECT_FALSE(fs::exists(socket_path_)) << "a refused start-up must not leave a socket";
    std::string direction;
    for (int i = 0; i < 50 && direction != "stopped"; ++i, std::this_thread::sleep_for(20ms))
      direction = emu_status().value("direction", "");
    EXPECT_EQ(direction, "stopped") << "refused start-up left the stand moving";
    return read_file(dir_ / "rigd.log");
  }
  void make_database() {
    add_specimen();
    add_method(short_method());
    // Checkpoint so the content is in the main file, then corrupt that.
    SQLite::Database db(db_path_, SQLite::OPEN_READWRITE);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
};

TEST_F(StartupRefusal, CorruptPageIsRefusedWithWhatToDo) {
  make_database();
  {
    std::fstream f(db_path_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(2 * 4096);  // page 3: a table's b-tree page
    const std::string junk(4096, '\xAB');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const std::string log = expect_refused();
  EXPECT_NE(log.find("corrupt"), std::string::npos) << log;
  EXPECT_NE(log.find("restore it from a backup or move it aside"), std::string::npos) << log;
}

TEST_F(StartupRefusal, NotADatabaseIsRefusedWithWhatToDo) {
  std::ofstream(db_path_) << std::string(8192, 'z');
  const std::string log = expect_refused();
  EXPECT_NE(log.find("corrupt or not an SQLite database"), std::string::npos) << log;
  EXPECT_NE(log.find("move it aside"), std::string::npos) << log;
}

TEST_F(StartupRefusal, NewerSchemaIsRefusedWithWhatToDo) {
  make_database();
  {
    SQLite::Database db(db_path_, SQLite::OPEN_READWRITE);
    db.exec("PRAGMA user_version = 999");
  }
  const std::string log = expect_refused();
  EXPECT_NE(log.find("newer than this SoilRig"), std::string::npos) << log;
  EXPECT_NE(log.find("upgrade SoilRig"), std::string::npos) << log;
  // Refused means untouched: the version is still the newer one.
  SQLite::Database db(db_path_, SQLite::OPEN_READONLY);
  EXPECT_EQ(db.execAndGet("PRAGMA user_version").getInt(), 999);
}

TEST_F(StartupRefusal, BadSocketGroupIsRefusedAfterTheStop) {
  const std::string log = expect_refused("socket_group = \"no-such-group-soilrig\"\n");
  EXPECT_NE(log.find("socket_group 'no-such-group-soilrig' does not exist"), std::string::npos) << log;
}
