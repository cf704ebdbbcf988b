// rig — the technician's tool. `rig --help` lists the commands.
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "cli_docs.hpp"
#include "command_registry.hpp"
#include "rig/control/config.hpp"  // rigd's configuration (rig::control)
#include "rig/common/build_info.hpp"

namespace {

// A --config file that is missing or wrong: exit code 2, as rigd gives for the same file.
struct ConfigFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --config FILE: the database and control socket rigd is configured with, and its
// [campaign] defaults, read by rigd's parser. An explicit --db / --socket wins (they are
// stored before this runs: CLI11 runs the option callbacks in the order the options were
// added, before any command's); the executor flags win over [campaign] (executor_cli_options.hpp).
void take_paths_from_rigd_config(const std::string& path, rig::cli::GlobalOptions& global) {
  global.config_path = path;
  rig::control::Config cfg;
  try {
    cfg = rig::control::load_config(path);
  } catch (const std::exception& e) {
    throw ConfigFileError(e.what());  // names the file (and line and key)
  }
  if (global.db_path.empty()) global.db_path = cfg.database;
  if (global.socket_path.empty()) global.socket_path = cfg.socket;
  global.campaign = cfg.campaign;
}

// The installed rig's config (systemd/rigd.toml, copied to /etc/soilrig/ by the admin):
// the database and socket rigd runs with, so a technician's bare `rig status` finds the
// daemon. Only when nothing else says where the data is (no --config, --db, --socket,
// RIG_HOME); RIG_DB / RIG_SOCKET / RIG_CAMPAIGN_ROOT still win for their path.
// RIG_SYSTEM_CONFIG names another file (the tests'), or none when empty.
std::string system_config_path() {
  if (const char* p = std::getenv("RIG_SYSTEM_CONFIG")) return p;
  return "/etc/soilrig/rigd.toml";
}

void take_paths_from_system_config(rig::cli::GlobalOptions& global) {
  if (!global.config_path.empty() || !global.db_path.empty() || !global.socket_path.empty()) return;
  if (const char* h = std::getenv("RIG_HOME"); h && *h) return;
  const std::string path = system_config_path();
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return;
  take_paths_from_rigd_config(path, global);
  if (std::getenv("RIG_DB")) global.db_path.clear();
  if (std::getenv("RIG_SOCKET")) global.socket_path.clear();
  if (std::getenv("RIG_CAMPAIGN_ROOT")) global.campaign.campaign_root.reset();
  spdlog::debug("paths from the system config {}: database {}, socket {}", path, global.db_path, global.socket_path);
}

// Exit status and environment, the footer of `rig --help` (README "Running a trial").
constexpr const char* kHelpFooter =
    "Exit status: 0 done; 1 the command failed; 2 usage or configuration error (an unknown option\n"
    "or command, a bad value, a missing or wrong --config file).\n"
    "Environment:\n"
    "  RIG_HOME    data directory (default ./var): soilrig.db, rigd.sock, exports/\n"
    "  RIG_DB      database file when neither --db nor --config names one\n"
    "  RIG_SOCKET  rigd control socket when neither --socket nor --config names one\n"
    "  RIG_SYSTEM_CONFIG  rigd configuration whose database and socket are used when none of\n"
    "              --config, --db, --socket, RIG_HOME is given (default /etc/soilrig/rigd.toml,\n"
    "              if it exists; empty: none)\n"
    "  RIG_CAMPAIGN_ROOT  shared folder of the Slurm campaigns (--executor slurm, rig campaign)\n"
    "              when neither --campaign-root nor --config's [campaign] campaign_root names one\n"
    "  USER        rig run's default --operator, and the OS user stored with a trial";

// Every message rig prints about a failure starts "rig: ", CLI11's own included.
std::string prefixed_failure(const CLI::App* app, const CLI::Error& e) {
  return "rig: " + CLI::FailureMessage::simple(app, e);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SoilRig: soil-metal adhesion rig and its DEM twin"};
  app.require_subcommand(1);
  app.set_version_flag("--version", rig::common::version_line("rig"));
  app.footer(kHelpFooter);
  app.failure_message(prefixed_failure);
  rig::cli::GlobalOptions global;
  app.add_option("--db", global.db_path, "SQLite database to use directly (offline commands)");
  app.add_option("--socket", global.socket_path, "rigd control socket");
  app.add_option_function<std::string>(
      "--config", [&global](const std::string& path) { take_paths_from_rigd_config(path, global); },
      "rigd configuration (TOML): use its [storage] database, [control] socket and [campaign] defaults");
  app.add_flag("-v,--verbose", global.verbose, "debug logging");
  rig::cli::add_all_groups(app, global);
  rig::cli_docs::add_doc_options(app, {"rig", std::string(rig::common::version()), {"rigd", "rig-emulate"}});
  // After the options (--config, --db, --socket are stored), before any command's callback.
  app.parse_complete_callback([&global] {
    if (global.verbose) spdlog::set_level(spdlog::level::debug);
    take_paths_from_system_config(global);
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are ParseErrors with exit code 0; every other one is a usage
    // error (CLI11's own codes 101-116 are not documented to the user): 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const ConfigFileError& e) {
    std::cerr << "rig: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rig: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
