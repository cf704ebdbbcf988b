// rigd's command line: parse the arguments, load the configuration, run the daemon.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_docs.hpp"
#include "daemon.hpp"
#include "rig/common/build_info.hpp"

namespace rig::rigd {

int rigd_main(int argc, char** argv) {
  CLI::App app{"rigd: the SoilRig acquisition daemon"};
  app.set_version_flag("--version", common::version_line("rigd"));
  app.footer("Exit status: 0 stopped (SIGTERM, SIGINT); 2 usage or configuration error, or start-up failed (the unit's\n"
             "RestartPreventExitStatus=2: restarting would fail the same way).");
  app.failure_message(
      [](const CLI::App* a, const CLI::Error& e) { return "rigd: " + CLI::FailureMessage::simple(a, e); });
  std::string config_path;
  bool verbose = false, print_config = false;
  app.add_option("-c,--config", config_path, "TOML configuration (default: embedded defaults, see README)");
  app.add_flag("-v,--verbose", verbose, "debug logging");
  app.add_flag("--check-config", print_config, "parse the configuration, print the result and exit");
  cli_docs::add_doc_options(app, {"rigd", std::string(common::version()), {"rig", "rig-emulate"}});
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help, --version: 0; a usage error: 2, as a bad config
  }
  // Logs go to stderr (journald under systemd); stdout stays free for --check-config.
  spdlog::set_default_logger(spdlog::stderr_color_mt("rigd"));
  if (verbose) spdlog::set_level(spdlog::level::debug);
  control::Config cfg;
  try {
    cfg = config_path.empty() ? control::default_config() : control::load_config(config_path);
  } catch (const std::exception& e) {
    std::cerr << "rigd: configuration error: " << e.what() << "\n";
    return 2;
  }
  if (print_config) {
    std::cout << "config " << cfg.source << ": database " << cfg.database << ", socket " << cfg.socket
              << ", indicator " << cfg.indicator.port << " " << cfg.indicator.baud << " " << cfg.indicator.framing
              << " " << daq::to_string(cfg.indicator.format) << "/" << daq::to_string(cfg.indicator.mode) << ", stand "
              << cfg.stand.port << "\n";
    return 0;
  }
  Daemon d(std::move(cfg));
  return d.run();
}

}  // namespace rig::rigd
