#pragma once
// The rig fixture of the end-to-end and reliability suites: a real rig-emulate on
// pseudo-terminals, a real rigd on its config, a real SQLite file, all in a fresh
// temporary directory per test (kept when the test fails: emulate.log, rigd.log, the
// database). RIGD_BIN and RIG_EMULATE_BIN name the executables (set by CMake).
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "control_client.hpp"
#include "rig/common/method.hpp"
#include "rig/db/store.hpp"
#include "rig/test/child_process.hpp"
#include "rig/test/temp_dir.hpp"

namespace rig::test {

// A quick protocol for the tests: the logic of paper-500 on a shorter path (10 mm at
// 500 mm/min, out at 60 mm/min) so a whole trial takes ~15 s instead of ~7 min.
common::TestMethod quick_method();

// The end-to-end tests' emulated soil (rig-emulate TOML): 4 N/mm, 40 N at 10 mm, from 3 mm
// below the stand's zero, 1.5 N of adhesion, at 115200 baud and without indicator noise, so
// a trial's peaks are the law's to within one indicator step.
inline constexpr const char* kQuietLinearSoil =
    "[indicator]\nbaud = 115200\nnoise-steps = 0.0\n"
    "[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n";

class RigTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;  // stops rigd, then the emulator

  // Emulator TOML (top-level keys are added by the fixture).
  void start_emulator(const std::string& toml = "");
  void start_daemon(const std::string& extra_toml = "");
  // The pieces of start_daemon, for tests that spawn rigd themselves (a wrapper, an
  // environment): writes rigd.toml and returns its path; waits until rigd_ accepts a
  // connection on the control socket.
  std::string write_daemon_config(const std::string& extra_toml = "");
  void wait_serving();
  void stop_daemon(int sig = SIGTERM);
  // Waits until rigd says both instruments are connected and the frame rate is known.
  nlohmann::json wait_connected(std::chrono::seconds timeout = std::chrono::seconds(15));
  nlohmann::json status();
  std::string emu(const std::string& line);  // emulator control command
  nlohmann::json emu_status();

  db::Id add_specimen();  // paper Table 8, sandy loam at 20 % (common::reference_specimen)
  db::Id add_method(const common::TestMethod& m);
  // Starts a trial; returns the start reply.
  nlohmann::json start(db::Id specimen, const std::string& method);
  // Waits for the "finished" event of trial id (subscribe first: start_and_follow does).
  nlohmann::json start_and_follow(db::Id specimen, const std::string& method,
                                  const std::function<void(const nlohmann::json&)>& on_event = {},
                                  std::chrono::seconds timeout = std::chrono::seconds(90));
  std::unique_ptr<db::Store> open_store();

  TempDir dir_{"rig-e2e"};  // declared first: outlives the processes writing into it
  std::string db_path_, recovery_dir_, socket_path_, emu_socket_;
  std::string storage_toml_extra_;  // more keys of rigd's [storage] section (lines)
  std::unique_ptr<Child> emu_, rigd_;
  std::string rigd_toml_extra_;
};

}  // namespace rig::test
