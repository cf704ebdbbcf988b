// rig — the technician's tool. `rig --help` lists the commands.
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SoilRig: soil-metal adhesion rig and its DEM twin"};
  app.require_subcommand(1);
  rig::cli::GlobalOptions global;
  app.add_option("--db", global.db_path, "SQLite database to use directly (offline commands)");
  app.add_option("--socket", global.socket_path, "rigd control socket");
  app.add_option("--config", global.config_path, "rigd configuration (TOML) to take db/socket from");
  app.add_flag("-v,--verbose", global.verbose, "debug logging");
  rig::cli::add_all_groups(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "rig: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
