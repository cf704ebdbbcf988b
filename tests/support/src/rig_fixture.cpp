#include "rig/test/rig_fixture.hpp"

#include <cstdlib>
#include <fstream>
#include <thread>

#include "rig/common/reference.hpp"
#include "rig/test/line_socket.hpp"

namespace rig::test {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

common::TestMethod quick_method() {
  auto m = *common::find_builtin_method("paper-500");
  m.name = "e2e-quick";
  m.version = 1;
  m.description = "end-to-end test: 10 mm at 500 mm/min, out at 60 mm/min";
  m.approach_speed_mm_min = 120.0;
  m.penetration_depth_mm = 10.0;
  m.extraction_speed_mm_min = 60.0;
  m.extraction_overtravel_mm = 2.0;
  m.return_speed_mm_min = 300.0;
  m.return_height_mm = 3.0;
  return m;
}

void RigTest::SetUp() {
  fs::create_directories(dir_ / "dev");
  db_path_ = (dir_ / "soilrig.db").string();
  recovery_dir_ = (dir_ / "recovery").string();
  socket_path_ = (dir_ / "rigd.sock").string();
  emu_socket_ = (dir_ / "emulate.sock").string();
  // rigd's embedded defaults look for the emulators' links under $RIG_HOME/dev/.
  setenv("RIG_HOME", dir_.path().c_str(), 1);
}

void RigTest::TearDown() {
  rigd_.reset();
  emu_.reset();
}

void RigTest::start_emulator(const std::string& toml) {
  const auto cfg = dir_ / "emulate.toml";
  std::ofstream(cfg) << "indicator-link = \"" << (dir_ / "dev/indicator").string() << "\"\n"
                     << "stand-link = \"" << (dir_ / "dev/stand").string() << "\"\n"
                     << "control = \"" << emu_socket_ << "\"\n"
                     << toml << "\n";
  emu_ = std::make_unique<Child>(std::vector<std::string>{RIG_EMULATE_BIN, "--config", cfg.string()},
                                 (dir_ / "emulate.log").string());
  auto ready = emu_->wait_for_line("READY", 10s);
  ASSERT_TRUE(ready) << "rig-emulate did not print READY (see " << (dir_ / "emulate.log") << ")";
}

namespace {
// The tests reconnect faster than the 1 s default; merged into a [daemon] table the
// test may bring itself (TOML forbids defining a table twice).
std::string merge_section(const std::string& extra, const std::string& section, const std::string& keys) {
  const std::string header = "[" + section + "]\n";
  auto at = extra.find(header);
  if (at == std::string::npos) return extra + "\n" + header + keys;
  std::string s = extra;
  s.insert(at + header.size(), keys);
  return s;
}
// Faster reconnects than the 1 s default, and instrument timeouts of 1.5 s instead of
// 0.5 s: these tests check the protocol, not how fast a loaded CI host schedules the
// emulator (the timeout logic itself is tested in trial_runner_test and by the faults).
std::string daemon_section(const std::string& extra) {
  std::string s = extra.find("reconnect_interval_ms") == std::string::npos
                      ? merge_section(extra, "daemon", "reconnect_interval_ms = 200\n")
                      : extra;  // the test's own interval
  if (s.find("indicator_timeout_ms") == std::string::npos)
    s = merge_section(s, "safety", "indicator_timeout_ms = 1500\nstand_timeout_ms = 1500\n");
  return s;
}
}  // namespace

std::string RigTest::write_daemon_config(const std::string& extra) {
  const auto cfg = dir_ / "rigd.toml";
  std::ofstream(cfg) << "[storage]\ndatabase = \"" << db_path_ << "\"\nrecovery_dir = \"" << recovery_dir_ << "\"\n"
                     << storage_toml_extra_
                     << "[control]\nsocket = \"" << socket_path_ << "\"\n"
                     << daemon_section(extra) << "\n";
  return cfg.string();
}

void RigTest::start_daemon(const std::string& extra) {
  const auto cfg = write_daemon_config(extra);
  rigd_ = std::make_unique<Child>(std::vector<std::string>{RIGD_BIN, "--config", cfg},
                                  (dir_ / "rigd.log").string());
  wait_serving();
}

void RigTest::wait_serving() {
  // Serving = a connection is accepted (a killed daemon's stale socket file is not enough).
  bool serving = false;
  for (int i = 0; i < 200 && !serving && rigd_->running(); ++i) {
    try {
      cli::ControlClient probe(socket_path_);
      serving = true;
    } catch (const std::exception&) {
      std::this_thread::sleep_for(25ms);
    }
  }
  ASSERT_TRUE(serving) << "rigd does not serve its socket (see " << (dir_ / "rigd.log") << ")";
}

void RigTest::stop_daemon(int sig) {
  if (!rigd_) return;
  rigd_->signal(sig);
  rigd_->wait(10s);
  rigd_.reset();
}

json RigTest::status() {
  cli::ControlClient c(socket_path_);
  return c.request({{"cmd", "status"}});
}

json RigTest::wait_connected(std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  json s;
  while (std::chrono::steady_clock::now() < end) {
    s = status();
    if (s["indicator"].value("connected", false) && s["stand"].value("connected", false) &&
        s["indicator"].value("frame_rate_hz", 0.0) > 0.0)
      return s;
    std::this_thread::sleep_for(100ms);
  }
  ADD_FAILURE() << "instruments not connected: " << s.dump();
  return s;
}

std::string RigTest::emu(const std::string& line) { return unix_request(emu_socket_, line); }

json RigTest::emu_status() { return json::parse(emu("status")); }

std::unique_ptr<db::Store> RigTest::open_store() { return std::make_unique<db::Store>(db::Store::open(db_path_)); }

db::Id RigTest::add_specimen() {
  return open_store()->add_specimen(common::reference_specimen("sandy loam", 20));
}

db::Id RigTest::add_method(const common::TestMethod& m) { return open_store()->ensure_method(m); }

json RigTest::start(db::Id specimen, const std::string& method) {
  cli::ControlClient c(socket_path_);
  return c.request({{"cmd", "start"}, {"specimen_id", specimen}, {"method", method}});
}

json RigTest::start_and_follow(db::Id specimen, const std::string& method,
                               const std::function<void(const json&)>& on_event, std::chrono::seconds timeout) {
  cli::ControlClient c(socket_path_);
  c.request({{"cmd", "subscribe"}});
  json r = c.request({{"cmd", "start"}, {"specimen_id", specimen}, {"method", method}});
  if (!r.value("ok", false)) {
    ADD_FAILURE() << "start refused: " << r.dump();
    return r;
  }
  const auto id = r.value("trial_id", 0L);
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    auto ev = c.next(500);
    if (!ev) {
      if (c.closed()) break;
      continue;
    }
    if (ev->value("trial_id", 0L) != id) continue;
    if (on_event) on_event(*ev);
    if (ev->value("event", "") == "finished") return *ev;
  }
  ADD_FAILURE() << "trial " << id << " did not finish";
  return json{{"trial_id", id}};
}

}  // namespace rig::test
