// Motion stops first, on the real daemon and the emulated rig:
//   - a stand left moving by a killed rigd is stopped by the restarted one within 1 s,
//     even with a 1 GB database to check before serving (kill-to-stop, median and max);
//   - `rig abort` with no trial running stops the stand, and motion rigd did not command
//     (the stand's own keypad, a lost stop) is stopped and watched until at rest;
//   - SIGHUP mid-trial is logged and ignored (the trial completes); SIGTERM with the first
//     stop lost on the line still leaves the stand stopped (rest confirmed before exit);
//   - one rigd per database and per serial port: a second one exits 2 naming the first,
//     and the first's trial completes.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include "reliability.hpp"
#include "rig/test/files.hpp"

using namespace rig;
using namespace rig::test;
using namespace rig::reliability;
using nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

class MotionStopsFirst : public RigTest {
 protected:
  void bring_up() {
    start_emulator(kEmulator);
    start_daemon(kDaemon);
    wait_connected();
    spec_ = add_specimen();
    add_method(short_method());
  }
  // Polls the emulator until its stand reports `direction`; false after `timeout`.
  bool wait_direction(const std::string& direction, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (emu_status().value("direction", "") == direction) return true;
      std::this_thread::sleep_for(2ms);
    }
    return emu_status().value("direction", "") == direction;
  }
  // A config for a second rigd (its own file, socket and, if given, database).
  std::string second_config(const std::string& socket, const std::string& database) {
    const auto saved_socket = socket_path_, saved_db = db_path_;
    socket_path_ = socket;
    db_path_ = database;
    const auto cfg = write_daemon_config(kDaemon);
    socket_path_ = saved_socket;
    db_path_ = saved_db;
    const auto second = (dir_ / "rigd2.toml").string();
    fs::rename(cfg, second);
    return second;
  }
  // Subscribes, starts a trial and returns once the stand is driving it (a sample event
  // 300 ms or more after the start); the client stays subscribed.
  std::unique_ptr<cli::ControlClient> start_moving_trial(db::Id& id) {
    auto c = std::make_unique<cli::ControlClient>(socket_path_);
    c->request({{"cmd", "subscribe"}});
    json r = c->request({{"cmd", "start"}, {"specimen_id", spec_}, {"method", "rel-short"}});
    EXPECT_TRUE(r.value("ok", false)) << r.dump();
    id = r.value("trial_id", 0L);
    const auto t0 = std::chrono::steady_clock::now();
    const auto end = t0 + 10s;
    while (std::chrono::steady_clock::now() < end) {
      auto ev = c->next(200);
      if (ev && ev->value("event", "") == "sample" && std::chrono::steady_clock::now() - t0 >= 300ms) break;
    }
    EXPECT_NE(emu_status().value("direction", ""), "stopped") << "the trial does not drive the stand";
    return c;
  }
  json follow_to_finish(cli::ControlClient& c, db::Id id, std::chrono::seconds timeout = 60s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end && !c.closed()) {
      auto ev = c.next(500);
      if (ev && ev->value("trial_id", 0L) == id && ev->value("event", "") == "finished") return *ev;
    }
    ADD_FAILURE() << "trial " << id << " did not finish";
    return {};
  }
  db::Id spec_ = 0;
};

// ---- item: rig abort and the idle watch

TEST_F(MotionStopsFirst, AbortWithNoTrialStopsTheStand) {
  bring_up();
  std::this_thread::sleep_for(2s);  // past the watch armed when the stand connected
  ASSERT_EQ(emu("move down"), "ok");
  cli::ControlClient c(socket_path_);
  json r = c.request({{"cmd", "abort"}, {"reason", "operator, no trial"}});
  EXPECT_TRUE(r.value("ok", false)) << r.dump();
  EXPECT_TRUE(r.value("stopped", false)) << r.dump();
  EXPECT_TRUE(wait_direction("stopped", 500ms)) << emu_status().dump();
#ifdef RIG_BIN
  // The technician's command, with no trial: exit 0 and says the stand was told to stop.
  ASSERT_EQ(emu("move up"), "ok");
  const std::string cmd = "RIG_SOCKET='" + socket_path_ + "' '" + RIG_BIN + "' abort 2>&1";
  std::string out;
  int rc = -1;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[512];
    while (fgets(buf, sizeof buf, p)) out += buf;
    rc = pclose(p);
  }
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("stand told to stop"), std::string::npos) << out;
  EXPECT_TRUE(wait_direction("stopped", 500ms)) << emu_status().dump();
#endif
}

TEST_F(MotionStopsFirst, MotionWithNoTrialIsStoppedByTheWatch) {
  bring_up();
  std::this_thread::sleep_for(2s);  // past the watch armed when the stand connected
  ASSERT_EQ(emu("move down"), "ok");
  EXPECT_TRUE(wait_direction("stopped", 1s)) << "uncommanded motion not stopped: " << emu_status().dump();
  // The first stop lost: the watch repeats it until the stand is at rest.
  std::this_thread::sleep_for(2s);
  ASSERT_EQ(emu("ignore-stops 1"), "ok");
  ASSERT_EQ(emu("move up"), "ok");
  EXPECT_TRUE(wait_direction("stopped", 2s)) << emu_status().dump();
  EXPECT_EQ(emu_status().value("stops_ignored", 0), 1);
  EXPECT_EQ(status().value("state", ""), "idle");
}

// ---- item: shutdown confirms rest, SIGHUP

TEST_F(MotionStopsFirst, SighupMidTrialIsLoggedAndTheTrialCompletes) {
  bring_up();
  db::Id id = 0;
  auto c = start_moving_trial(id);
  rigd_->signal(SIGHUP);
  json fin = follow_to_finish(*c, id);
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_TRUE(rigd_->running()) << "SIGHUP killed rigd";
  EXPECT_NE(read_file(dir_ / "rigd.log").find("reload not supported"), std::string::npos);
}

TEST_F(MotionStopsFirst, SigtermWithTheFirstStopLostLeavesTheStandStopped) {
  bring_up();
  db::Id id = 0;
  auto c = start_moving_trial(id);
  ASSERT_EQ(emu("ignore-stops 1"), "ok");
  rigd_->signal(SIGTERM);
  auto code = rigd_->wait(10s);
  ASSERT_TRUE(code) << "rigd did not exit on SIGTERM";
  EXPECT_EQ(*code, 0);
  rigd_.reset();
  const json e = emu_status();
  EXPECT_EQ(e.value("stops_ignored", 0), 1) << e.dump();
  EXPECT_EQ(e.value("direction", ""), "stopped") << "rigd exited with the stand moving: " << e.dump();
  EXPECT_EQ(read_counts(db_path_, id).status, "aborted");
}

// ---- item: one rigd per database and per port

TEST_F(MotionStopsFirst, SecondDaemonOnTheSameDatabaseIsRefusedAndTheTrialCompletes) {
  bring_up();
  db::Id id = 0;
  auto c = start_moving_trial(id);
  const auto socket2 = (dir_ / "rigd2.sock").string();
  Child second({RIGD_BIN, "--config", second_config(socket2, db_path_)}, (dir_ / "rigd2.log").string());
  auto code = second.wait(10s);
  EXPECT_TRUE(code) << "a second rigd on the same database is running";
  if (code) { EXPECT_EQ(*code, 2); }
  const std::string log = read_file(dir_ / "rigd2.log");
  EXPECT_NE(log.find("pid " + std::to_string(rigd_->pid())), std::string::npos) << log;
  EXPECT_NE(log.find(socket_path_), std::string::npos) << log;
  json fin = follow_to_finish(*c, id);
  EXPECT_EQ(fin.value("status", ""), "completed") << fin.dump();
  EXPECT_FALSE(fs::exists(socket2));
}

TEST_F(MotionStopsFirst, SecondDaemonOnTheSamePortIsRefusedWithoutTouchingIt) {
  bring_up();
  std::this_thread::sleep_for(2s);  // the first one's connect-time stop is done
  const auto stops_before = emu_status().value("stops_received", 0);
  const auto socket2 = (dir_ / "rigd2.sock").string();
  Child second({RIGD_BIN, "--config", second_config(socket2, (dir_ / "other.db").string())},
               (dir_ / "rigd2.log").string());
  auto code = second.wait(10s);
  EXPECT_TRUE(code) << "a second rigd on the same stand port is running";
  if (code) { EXPECT_EQ(*code, 2); }
  const std::string log = read_file(dir_ / "rigd2.log");
  EXPECT_NE(log.find("in use"), std::string::npos) << log;
  EXPECT_NE(log.find("pid " + std::to_string(rigd_->pid())), std::string::npos) << log;
  EXPECT_EQ(emu_status().value("stops_received", 0), stops_before) << "the second rigd wrote to the first one's stand";
  EXPECT_TRUE(status()["stand"].value("connected", false));
}

// ---- item: the stop before anything else at start-up

// SIGKILL rigd with the stand moving (it goes on moving: nobody stops it), restart rigd on
// a database of RIG_BIG_DB_MB (default 1024) MB: the time from the kill until the emulator
// reports the stand stopped covers the restart (exec, config, lock, stand port, stop) and
// the emulator's status polling (1 ms), not the database checks, which come after the stop.
// The file was just written, so it is in the page cache: a cold disk makes the start-up
// (kill-to-serving, printed) longer, not the stop.
TEST_F(MotionStopsFirst, KillToStopWithALargeDatabaseIsUnderOneSecond) {
  const int mb = env_int("RIG_BIG_DB_MB", 1024), runs = env_int("RIG_KILL_STOP_RUNS", 5);
  add_specimen();
  {
    SQLite::Database db(db_path_, SQLite::OPEN_READWRITE);
    db.exec("CREATE TABLE ballast(b BLOB)");
    SQLite::Transaction tx(db);
    SQLite::Statement ins(db, "INSERT INTO ballast VALUES (zeroblob(1048576))");
    for (int i = 0; i < mb; ++i) {
      ins.exec();
      ins.reset();
    }
    tx.commit();
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  std::printf("database %s: %.0f MB\n", db_path_.c_str(), fs::file_size(db_path_) / 1048576.0);
  start_emulator(kEmulator);
  // Each restart is killed as soon as its stop reached the stand (during its database
  // checks: a crash at any moment); the last one is left to serve, for the start-up time.
  std::vector<double> stop_ms;
  const auto cfg = write_daemon_config(kDaemon);
  std::chrono::steady_clock::time_point t0;
  for (int run = 0; run <= runs; ++run) {
    t0 = std::chrono::steady_clock::now();
    if (rigd_) {
      rigd_->signal(SIGKILL);
      rigd_->wait(5s);
      ASSERT_EQ(emu("move down"), "ok");  // the crosshead the killed rigd left driving
    }
    const auto stops = emu_status().value("stops_received", 0);
    rigd_ = std::make_unique<Child>(std::vector<std::string>{RIGD_BIN, "--config", cfg}, (dir_ / "rigd.log").string());
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (emu_status().value("stops_received", 0) == stops && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(1ms);
    if (run > 0) {
      ASSERT_TRUE(wait_direction("stopped", 1s)) << emu_status().dump();
      stop_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  bool serving = false;
  for (int i = 0; i < 4800 && !serving && rigd_->running(); ++i) {
    try {
      cli::ControlClient probe(socket_path_);
      serving = true;
    } catch (const std::exception&) {
      std::this_thread::sleep_for(25ms);
    }
  }
  ASSERT_TRUE(serving) << read_file(dir_ / "rigd.log");
  const double serving_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double max_stop = *std::max_element(stop_ms.begin(), stop_ms.end());
  std::printf("kill-to-stop with a %d MB database, %d runs: median %.0f ms, max %.0f ms "
              "(kill-to-serving of the last run: %.0f ms)\n",
              mb, runs, median(stop_ms), max_stop, serving_ms);
  EXPECT_LT(max_stop, 1000.0);
}

}  // namespace
