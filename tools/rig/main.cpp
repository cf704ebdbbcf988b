// rig — the technician's tool. `rig --help` lists the commands.
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>
#include <stdexcept>

#include "command_registry.hpp"
#include "config.hpp"  // rigd's configuration (tools/rigd, rigd_core)

namespace {

// A --config file that is missing or wrong: exit code 2, as rigd gives for the same file.
struct ConfigFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --config FILE: the database and control socket rigd is configured with, read by rigd's
// parser. An explicit --db / --socket wins (they are stored before this runs: CLI11 runs
// the option callbacks in the order the options were added, before any command's).
void take_paths_from_rigd_config(const std::string& path, rig::cli::GlobalOptions& global) {
  global.config_path = path;
  rig::rigd::Config cfg;
  try {
    cfg = rig::rigd::load_config(path);
  } catch (const std::exception& e) {
    throw ConfigFileError(e.what());  // names the file (and line and key)
  }
  if (global.db_path.empty()) global.db_path = cfg.database;
  if (global.socket_path.empty()) global.socket_path = cfg.socket;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SoilRig: soil-metal adhesion rig and its DEM twin"};
  app.require_subcommand(1);
  rig::cli::GlobalOptions global;
  app.add_option("--db", global.db_path, "SQLite database to use directly (offline commands)");
  app.add_option("--socket", global.socket_path, "rigd control socket");
  app.add_option_function<std::string>(
      "--config", [&global](const std::string& path) { take_paths_from_rigd_config(path, global); },
      "rigd configuration (TOML): use its [storage] database and [control] socket");
  app.add_flag("-v,--verbose", global.verbose, "debug logging");
  rig::cli::add_all_groups(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ConfigFileError& e) {
    std::cerr << "rig: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rig: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
