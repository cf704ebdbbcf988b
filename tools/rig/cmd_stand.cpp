// rig stand up|down|stop|jog|return: moving the cone through rigd (its watches: the soft
// limits, the force, the timeouts; refused while a trial runs).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "control_client.hpp"

namespace {

using nlohmann::json;
using rig::cli::ControlClient;

struct StandOptions {
  double jog_mm = 0.0;
  double speed_mm_min = 0.0;  // 0: rigd's default
  bool json_out = false;
};

void print_end(const json& ev, bool json_out) {
  if (json_out) {
    std::cout << ev.dump() << std::endl;
    return;
  }
  std::printf("%s: %s (%s): travel %.2f mm, moved %+.2f mm, force %.2f N\n", ev.value("what", "stand").c_str(),
              ev.value("end", "").c_str(), ev.value("reason", "").c_str(), ev.value("travel_mm", 0.0),
              ev.value("moved_mm", 0.0), ev.value("force_n", 0.0));
}

// Sends one stand request; for jog and return waits for the motion's end (a "stand" event).
void run_stand(const rig::cli::GlobalOptions& g, const std::string& action, const StandOptions& o) {
  ControlClient c(rig::cli::resolve_socket_path(g));
  const bool waits = action == "jog" || action == "return";
  if (waits) c.request({{"cmd", "subscribe"}});
  json req{{"cmd", "stand"}, {"action", action}};
  if (action == "jog") req["mm"] = o.jog_mm;
  if (o.speed_mm_min > 0) req["speed_mm_min"] = o.speed_mm_min;
  json r = c.request(req);
  if (!r.value("ok", false)) throw std::runtime_error("rigd refused: " + r.value("error", "?"));
  if (action == "stop") {
    if (r.contains("trial_id")) std::cout << "trial " << r.value("trial_id", 0) << " aborted\n";
    else std::cout << "stand told to stop\n";
    return;
  }
  if (r.value("done", false)) return print_end(r, o.json_out);
  const long id = r.value("motion_id", 0L);
  std::fprintf(stderr, "%s at %.1f mm/min from %.2f mm (at most %.0f s)\n", r.value("what", "").c_str(),
               r.value("speed_mm_min", 0.0), r.value("travel_mm", 0.0), r.value("timeout_s", 0.0));
  if (!waits) {
    std::cout << "moving " << action << ": `rig stand stop` stops it\n";
    return;
  }
  for (;;) {
    auto ev = c.next(2000);
    if (!ev) {
      if (c.closed()) throw std::runtime_error("rigd closed the connection during the motion");
      continue;
    }
    if (ev->value("event", "") != "stand" || ev->value("motion_id", 0L) != id) continue;
    print_end(*ev, o.json_out);
    if (ev->value("end", "") != "reached") throw std::runtime_error("the motion did not reach its target");
    return;
  }
}

void add_stand_commands(CLI::App& app, rig::cli::GlobalOptions& g) {
  static StandOptions so;
  auto* stand = app.add_subcommand(
      "stand",
      "Move the cone through rigd, outside a trial (refused while one runs: `rig abort`). Watched: the soft "
      "limits ([safety]), the force (moving down: stops above [safety] zero_preload_limit_n; moving up: on "
      "tension beyond the force limit), the indicator and the stand answering. Default speed 20 mm/min (the "
      "methods' approach speed); `up` 100 mm/min with a free cone");
  stand->require_subcommand(1);
  auto add = [&](const char* name, const char* help) {
    auto* sub = stand->add_subcommand(name, help);
    sub->add_option("--speed", so.speed_mm_min, "mm/min (0.5..300)")->check(CLI::Range(0.5, 300.0));
    sub->add_flag("--json", so.json_out, "print the end of the motion as JSON");
    sub->callback([&g, name] { run_stand(g, name, so); });
    return sub;
  };
  add("up", "move up until `rig stand stop`, the soft upper limit or 60 s");
  add("down", "move down until `rig stand stop`, the soft lower limit, a force or 60 s");
  add("stop", "stop the stand; during a trial: abort it, like `rig abort` (the cone then retreats above the "
              "contact; a second stop stops the retreat)");
  add("jog", "move by --mm X (up positive, e.g. --mm -2 goes 2 mm down) and wait; prints the travel")
      ->add_option("--mm", so.jog_mm, "distance, up positive")
      ->required();
  add("return", "bring the cone back above the last trial's contact point (contact + the method's "
                "return_height_mm) and wait; prints the travel and the force");
}

const bool registered = rig::cli::register_group("stand", &add_stand_commands);

}  // namespace
