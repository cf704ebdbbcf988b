// rig run | status | abort: the commands that talk to the running daemon.
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "control_client.hpp"

namespace {

using nlohmann::json;
using rig::cli::ControlClient;

struct RunOptions {
  long specimen = 0;
  std::string method;
  int replicates = 1;
  std::string operator_name;
  bool json_out = false;
  bool yes = false;
};

// Runs one trial and follows it to the end; returns the "finished" event.
json run_one(ControlClient& c, const RunOptions& o, bool tty) {
  json sub = c.request({{"cmd", "subscribe"}});
  json start{{"cmd", "start"}, {"specimen_id", o.specimen}, {"method", o.method}};
  std::string who = o.operator_name;
  if (who.empty()) {
    if (const char* u = std::getenv("USER"); u && *u) who = u;
    else if (const passwd* pw = getpwuid(geteuid())) who = pw->pw_name;
  }
  if (!who.empty()) start["operator"] = who;
  json reply = c.request(start);
  if (!reply.value("ok", false)) throw std::runtime_error("rigd refused the trial: " + reply.value("error", "?"));
  const long id = reply.value("trial_id", 0L);
  std::fprintf(stderr, "trial %ld started (indicator %.1f frames/s)\n", id, reply.value("frame_rate_hz", 0.0));
  std::string last_phase;
  for (;;) {
    auto ev = c.next(2000);
    if (!ev) {
      if (c.closed()) throw std::runtime_error("rigd closed the connection during trial " + std::to_string(id));
      continue;
    }
    const std::string kind = ev->value("event", "");
    if (ev->value("trial_id", 0L) != id) continue;
    if (kind == "sample") {
      if (tty)
        std::fprintf(stderr, "\r%-12s depth %7.2f mm  force %8.3f N   ", ev->value("phase", "").c_str(),
                     ev->value("depth_mm", 0.0), ev->value("force_n", 0.0));
    } else if (kind == "phase") {
      last_phase = ev->value("phase", "");
      std::fprintf(stderr, "%s[%s]\n", tty ? "\n" : "", last_phase.c_str());
    } else if (kind == "finished") {
      if (tty) std::fprintf(stderr, "\n");
      return *ev;
    }
  }
}

void add_run_command(CLI::App& app, rig::cli::GlobalOptions& g) {
  static RunOptions ro;
  auto* run = app.add_subcommand("run", "Run trial(s) on the rig through rigd");
  run->add_option("--specimen", ro.specimen, "specimen id (rig specimen list)")->required();
  run->add_option("--method", ro.method, "test method (rig method list)")->required();
  run->add_option("--replicates", ro.replicates, "number of trials; waits for you between them")->check(CLI::Range(1, 100));
  run->add_option("--operator", ro.operator_name, "who runs the trial (default: your user name)");
  run->add_flag("--json", ro.json_out, "print each result as JSON");
  run->add_flag("-y,--yes", ro.yes, "do not wait for Enter between replicates");
  run->callback([&g] {
    ControlClient c(rig::cli::resolve_socket_path(g));
    const bool tty = isatty(STDERR_FILENO);
    int failures = 0;
    for (int i = 1; i <= ro.replicates; ++i) {
      if (ro.replicates > 1) std::fprintf(stderr, "replicate %d of %d\n", i, ro.replicates);
      json fin = run_one(c, ro, tty);
      if (ro.json_out) std::cout << fin.dump() << std::endl;
      else
        std::cout << "trial " << fin.value("trial_id", 0L) << " " << fin.value("status", "") << ": compressive "
                  << fin.value("compressive_n", 0.0) << " N, adhesive " << fin.value("adhesive_n", 0.0) << " N"
                  << (fin.value("reason", "").empty() ? "" : " (" + fin.value("reason", "") + ")") << std::endl;
      if (fin.value("status", "") != "completed") ++failures;
      if (i < ro.replicates && !ro.yes) {
        std::fprintf(stderr, "Set up the next specimen, then press Enter (q + Enter to stop): ");
        std::string line;
        if (!std::getline(std::cin, line) || line == "q") break;
      }
    }
    if (failures) throw std::runtime_error(std::to_string(failures) + " trial(s) did not complete");
  });
}

// `rig status` as text: the daemon, each instrument, the storage, the trial.
void print_status(const json& s) {
  auto yes = [](const json& j) { return j.value("connected", false) ? "connected" : "NOT connected"; };
  std::cout << "rigd " << s.value("version", "") << " (" << s.value("build", "") << "): " << s.value("state", "") << "\n";
  const auto& ind = s["indicator"];
  std::cout << "indicator  " << yes(ind) << " on " << ind.value("port", "") << ", " << ind.value("frame_rate_hz", 0.0)
            << " frames/s, " << ind.value("force_n", 0.0) << " N"
            << (ind.value("error", "").empty() ? "" : "  [" + ind.value("error", "") + "]") << "\n";
  const auto& st = s["stand"];
  std::cout << "stand      " << yes(st) << " on " << st.value("port", "") << ", travel " << st.value("travel_mm", 0.0)
            << " mm" << (st.value("error", "").empty() ? "" : "  [" + st.value("error", "") + "]") << "\n";
  const auto& db = s["storage"];
  std::cout << "storage    " << (db.value("ok", false) ? "ok" : "FAILING: " + db.value("error", "")) << ", "
            << db.value("database", "") << ", " << db.value("pending", 0) << " pending\n";
  if (db.contains("message")) std::cout << "           " << db.value("message", "") << "\n";
  if (db.contains("recovery_file"))
    std::cout << "           recovery file " << db.value("recovery_file", "")
              << (db.value("recovery_error", "").empty() ? "" : " NOT written: " + db.value("recovery_error", "")) << "\n";
  if (s.contains("trial"))
    std::cout << "trial      " << s["trial"].value("id", 0) << " " << s["trial"].value("phase", "") << ", depth "
              << s["trial"].value("depth_mm", 0.0) << " mm, force " << s["trial"].value("force_n", 0.0) << " N\n";
  if (s.contains("last_trial"))
    std::cout << "last trial " << s["last_trial"].value("id", 0) << " " << s["last_trial"].value("status", "") << " "
              << s["last_trial"].value("reason", "") << "\n";
}

void add_status_command(CLI::App& app, rig::cli::GlobalOptions& g) {
  static bool status_json = false;
  auto* status = app.add_subcommand("status", "What the daemon and the instruments are doing");
  status->add_flag("--json", status_json, "raw JSON");
  status->callback([&g] {
    ControlClient c(rig::cli::resolve_socket_path(g));
    json s = c.request({{"cmd", "status"}});
    if (status_json) {
      std::cout << s.dump(2) << "\n";
      return;
    }
    print_status(s);
  });
}

void add_abort_command(CLI::App& app, rig::cli::GlobalOptions& g) {
  static std::string abort_reason = "rig abort";
  auto* abort = app.add_subcommand("abort", "Stop the stand and abort the running trial (with no trial: stop the stand)");
  abort->add_option("--reason", abort_reason, "reason stored with the trial");
  abort->callback([&g] {
    ControlClient c(rig::cli::resolve_socket_path(g));
    json r = c.request({{"cmd", "abort"}, {"reason", abort_reason}});
    if (!r.value("ok", false)) throw std::runtime_error(r.value("error", "abort refused"));
    if (r.contains("trial_id")) std::cout << "trial " << r.value("trial_id", 0) << " aborted\n";
    else std::cout << "no trial running: stand told to stop\n";
  });
}

void add_control_commands(CLI::App& app, rig::cli::GlobalOptions& g) {
  add_run_command(app, g);
  add_status_command(app, g);
  add_abort_command(app, g);
}

const bool registered = rig::cli::register_group("control", &add_control_commands);

}  // namespace
