#pragma once
// Self-registering command groups for `rig`. A cmd_<group>.cpp file defines
//   static const bool registered = rig::cli::register_group("sim", &add_sim_commands);
// and its add_* function attaches subcommands to the CLI11 app.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "rig/control/campaign_config.hpp"  // rigd's [campaign] section (rig::control)

namespace rig::cli {

// Options shared by every command (set before the subcommand's callback runs).
struct GlobalOptions {
  std::string db_path;       // --db: read/write a database directly (offline commands)
  std::string socket_path;   // --socket: the daemon's control socket
  std::string config_path;   // --config: the daemon's TOML (to find db and socket)
  bool verbose = false;
  // [campaign] of that TOML (or of the system config): defaults of the executor flags.
  rig::control::CampaignConfig campaign;
};

using AddCommands = std::function<void(CLI::App& app, GlobalOptions& global)>;

bool register_group(const std::string& name, AddCommands add);
void add_all_groups(CLI::App& app, GlobalOptions& global);

// The database path: --db, else the daemon config's [storage] path (--config, or the
// system config: main.cpp), else $RIG_DB, else the default
// (common/include/rig/common/paths.hpp; README "Where the data lives"). The socket alike.
std::string resolve_db_path(const GlobalOptions& g);
std::string resolve_socket_path(const GlobalOptions& g);

}  // namespace rig::cli
