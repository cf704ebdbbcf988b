// rig watch [TRIAL]: follow a running trial's live display from any terminal, to its end.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "control_client.hpp"
#include "signal_pipe.hpp"
#include "trial_follow.hpp"

namespace {

using nlohmann::json;

// Why trial `wanted` (0: any) cannot be watched, from rigd's status; "" when it can.
std::string not_watchable(const json& s, long wanted) {
  const long running = s.contains("trial") ? s["trial"].value("id", 0L) : 0L;
  if (running != 0 && (wanted == 0 || wanted == running)) return "";
  std::string why = wanted == 0 ? "no trial is running" : "trial " + std::to_string(wanted) + " is not running";
  if (running != 0) why += " (trial " + std::to_string(running) + " is)";
  if (s.contains("last_trial")) {
    const auto& lt = s["last_trial"];
    if (wanted == 0 || lt.value("id", 0L) == wanted) why += "; last trial: " + rig::cli::result_line(lt);
  }
  if (wanted != 0 && running == 0) why += "; `rig show " + std::to_string(wanted) + "` shows a stored trial";
  return why;
}

void add_watch_command(CLI::App& app, rig::cli::GlobalOptions& g) {
  static long trial = 0;
  auto* watch = app.add_subcommand("watch", "Follow the running trial's live display (phase, travel or depth, force, peaks) to its end");
  watch->add_option("trial", trial, "trial id (default: the running trial)");
  watch->footer(
      "Ctrl-C stops watching only: the trial goes on (rig abort stops it). Exit status: 0 the trial\n"
      "completed; 1 it was aborted, no such trial is running, or watching was stopped.");
  watch->callback([&g] {
    rig::cli::ControlClient c(rig::cli::resolve_socket_path(g));
    rig::cli::SignalPipe signals;
    // Subscribed before asking which trial runs: its "finished" event cannot slip between.
    c.request({{"cmd", "subscribe"}});
    json s = c.request({{"cmd", "status"}});
    if (auto why = not_watchable(s, trial); !why.empty()) throw std::runtime_error(why);
    const long id = s["trial"].value("id", 0L);
    std::fprintf(stderr, "watching trial %ld (%s, %s); Ctrl-C stops watching, not the trial\n", id,
                 s["trial"].value("method", "").c_str(), s["trial"].value("phase", "").c_str());
    auto end = rig::cli::follow_trial(c, id, isatty(STDERR_FILENO), &signals);
    if (end.signal)
      throw std::runtime_error(std::string(rig::cli::signal_description(*end.signal)) + ": stopped watching trial " +
                               std::to_string(id) + "; it goes on (rig watch " + std::to_string(id) +
                               " follows it again, rig abort stops it)");
    std::cout << rig::cli::result_line(*end.finished) << std::endl;
    if (end.finished->value("status", "") != "completed")
      throw std::runtime_error("trial " + std::to_string(id) + " did not complete");
  });
}

const bool registered = rig::cli::register_group("watch", &add_watch_command);

}  // namespace
