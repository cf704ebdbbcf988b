// rig run | status | abort: the commands that talk to the running daemon (rig watch:
// cmd_watch.cpp).
#include <poll.h>
#include <pwd.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "control_client.hpp"
#include "signal_pipe.hpp"
#include "trial_follow.hpp"

namespace {

using nlohmann::json;
using rig::cli::ControlClient;
using rig::cli::SignalPipe;

// How long rig run waits for rigd's "finished" event after sending the abort: the stop
// goes out at once, the end of the trial is committed durably (rigd allows that 3 s).
constexpr std::chrono::seconds kAbortWait{5};

struct RunOptions {
  long specimen = 0;
  std::string method;
  int replicates = 1;
  std::string operator_name;
  bool json_out = false;
  bool yes = false;
  bool detach = false;
};

// How one trial of rig run ended.
struct RunEnd {
  json finished;            // the "finished" event (empty when detached)
  bool interrupted = false;  // aborted by rig run on a signal
  bool detached = false;     // --detach: left running once started
};

std::string operator_of(const RunOptions& o) {
  if (!o.operator_name.empty()) return o.operator_name;
  if (const char* u = std::getenv("USER"); u && *u) return u;
  if (const passwd* pw = getpwuid(geteuid())) return pw->pw_name;
  return {};
}

// A signal while rig run follows trial `id`: the trial is aborted (the existing abort
// request: rigd stops the stand first) and its end awaited, at most kAbortWait; a second
// signal while waiting only ends the wait (the stop is out already).
RunEnd interrupted(ControlClient& c, long id, int sig, bool tty, SignalPipe& signals) {
  const std::string reason = std::string("interrupted by ") + rig::cli::signal_description(sig) + " (rig run)";
  json r = c.request({{"cmd", "abort"}, {"reason", reason}});
  if (!r.value("ok", false)) throw std::runtime_error("trial " + std::to_string(id) + ": abort refused: " + r.value("error", "?"));
  std::fprintf(stderr, "rig: %s: aborting trial %ld (stand told to stop)\n", rig::cli::signal_description(sig), id);
  auto end = rig::cli::follow_trial(c, id, tty, &signals, kAbortWait);
  if (end.finished) return {*end.finished, true, false};
  throw std::runtime_error("trial " + std::to_string(id) + ": abort sent, the stand told to stop; " +
                           (end.signal ? std::string("not waiting for the trial's end")
                                       : "rigd did not report the trial's end within " +
                                             std::to_string(kAbortWait.count()) + " s") +
                           " (rig status shows it)");
}

// Starts one trial and follows it to the end (or to a signal); with --detach returns as
// soon as rigd has acknowledged the start.
RunEnd run_one(ControlClient& c, const RunOptions& o, bool tty, SignalPipe& signals) {
  if (!o.detach) c.request({{"cmd", "subscribe"}});
  json start{{"cmd", "start"}, {"specimen_id", o.specimen}, {"method", o.method}};
  if (auto who = operator_of(o); !who.empty()) start["operator"] = who;
  json reply = c.request(start);
  if (!reply.value("ok", false)) throw std::runtime_error("rigd refused the trial: " + reply.value("error", "?"));
  const long id = reply.value("trial_id", 0L);
  std::fprintf(stderr, "trial %ld started (indicator %.1f frames/s)\n", id, reply.value("frame_rate_hz", 0.0));
  if (o.detach) {  // on stdout, for a script: which trial runs, and how to follow it
    if (o.json_out) std::cout << json{{"trial_id", id}, {"status", "running"}}.dump() << std::endl;
    else std::cout << "trial " << id << " running: `rig watch " << id << "` follows it, `rig abort` stops it" << std::endl;
    return {json{}, false, true};
  }
  auto end = rig::cli::follow_trial(c, id, tty, &signals);
  if (end.finished) return {*end.finished};
  return interrupted(c, id, *end.signal, tty, signals);
}

// Between replicates: true on Enter, false on "q", end of input or a signal.
bool wait_for_enter(SignalPipe& signals) {
  std::fprintf(stderr, "Set up the next specimen, then press Enter (q + Enter to stop): ");
  std::string line;
  for (;;) {
    pollfd pfd[2] = {{STDIN_FILENO, POLLIN, 0}, {signals.fd(), POLLIN, 0}};
    if (::poll(pfd, 2, -1) < 0) continue;  // EINTR
    if (pfd[1].revents & POLLIN) {
      std::fprintf(stderr, "\nrig: %s: no more replicates\n", rig::cli::signal_description(*signals.take()));
      return false;
    }
    char ch;
    if (::read(STDIN_FILENO, &ch, 1) != 1) return false;
    if (ch == '\n') return line != "q";
    line += ch;
  }
}

void print_result(const json& fin, bool json_out) {
  if (json_out) std::cout << fin.dump() << std::endl;
  else std::cout << rig::cli::result_line(fin) << std::endl;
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
  auto* detach = run->add_flag("--detach", ro.detach,
                               "start the trial and return at once, printing its id (follow it with rig watch N)");
  detach->excludes(run->get_option("--replicates"));
  run->footer(
      "Ctrl-C, SIGTERM or closing the terminal (SIGHUP) aborts the running trial: the stand stops, the\n"
      "trial is stored aborted with the reason \"interrupted by Ctrl-C (rig run)\" and rig exits 1. A\n"
      "second Ctrl-C stops waiting for rigd to confirm (the stop is sent already). With --detach rig\n"
      "exits 0 once rigd has started the trial; `rig watch N` follows it from any terminal, `rig abort`\n"
      "stops it.");
  run->callback([&g] {
    ControlClient c(rig::cli::resolve_socket_path(g));
    SignalPipe signals;  // before the start: a Ctrl-C from here on aborts, never orphans, a trial
    const bool tty = isatty(STDERR_FILENO);
    int failures = 0;
    for (int i = 1; i <= ro.replicates; ++i) {
      if (ro.replicates > 1) std::fprintf(stderr, "replicate %d of %d\n", i, ro.replicates);
      RunEnd end = run_one(c, ro, tty, signals);
      if (end.detached) break;
      print_result(end.finished, ro.json_out);
      if (end.interrupted && end.finished.value("status", "") == "aborted")
        throw std::runtime_error("trial " + std::to_string(end.finished.value("trial_id", 0L)) +
                                 " aborted: " + end.finished.value("reason", ""));
      if (end.finished.value("status", "") != "completed") ++failures;
      if (end.interrupted) break;  // it completed before the abort arrived: no more replicates
      if (i < ro.replicates && !ro.yes && !wait_for_enter(signals)) break;
    }
    if (failures) throw std::runtime_error(std::to_string(failures) + " trial(s) did not complete");
  });
}

// One instrument's line of `rig status`: its reading only while it answers (rigd leaves
// force_n / travel_mm out otherwise), else how long ago it was last heard.
std::string instrument_state(const json& j) {
  const bool connected = j.value("connected", false), answering = j.value("answering", false);
  std::string s = connected ? (answering ? "connected" : "connected but NOT answering") : "NOT connected";
  if (!answering) {
    const auto& seen = j["last_seen_s"];
    char buf[64];
    if (seen.is_number()) std::snprintf(buf, sizeof buf, " (last reading %.1f s ago)", seen.get<double>());
    else std::snprintf(buf, sizeof buf, " (no reading yet)");
    s += buf;
  }
  return s;
}

std::string instrument_error(const json& j) {
  return j.value("error", "").empty() ? "" : "  [" + j.value("error", "") + "]";
}

// `rig status` as text: the daemon, each instrument, the storage, the trial.
void print_status(const json& s) {
  std::cout << "rigd " << s.value("version", "") << " (" << s.value("build", "") << "): " << s.value("state", "") << "\n";
  const auto& ind = s["indicator"];
  std::cout << "indicator  " << instrument_state(ind) << " on " << ind.value("port", "");
  if (ind.contains("force_n"))
    std::cout << ", " << ind.value("frame_rate_hz", 0.0) << " frames/s, " << ind.value("force_n", 0.0) << " N";
  std::cout << instrument_error(ind) << "\n";
  const auto& st = s["stand"];
  std::cout << "stand      " << instrument_state(st) << " on " << st.value("port", "");
  if (st.contains("travel_mm")) std::cout << ", travel " << st.value("travel_mm", 0.0) << " mm";
  std::cout << instrument_error(st) << "\n";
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

// What keeps the rig from running a trial, for the exit status: "" when nothing.
std::string status_problems(const json& s) {
  std::string p;
  auto add = [&p](const std::string& what) { p += (p.empty() ? "" : ", ") + what; };
  for (const char* name : {"indicator", "stand"}) {
    const auto& j = s[name];
    if (!j.value("connected", false)) add(std::string(name) + " not connected");
    else if (!j.value("answering", false)) add(std::string(name) + " not answering");
  }
  if (!s["storage"].value("ok", false)) add("storage failing");
  return p;
}

void add_status_command(CLI::App& app, rig::cli::GlobalOptions& g) {
  static bool status_json = false;
  auto* status = app.add_subcommand("status", "What the daemon and the instruments are doing");
  status->add_flag("--json", status_json, "raw JSON");
  status->footer(
      "Exit status (text and --json alike): 0 both instruments answer and the storage is ok; 1 an\n"
      "instrument is not connected or not answering, the storage is failing, or rigd cannot be\n"
      "reached; 2 usage or configuration error. An instrument that does not answer shows no reading.");
  status->callback([&g] {
    ControlClient c(rig::cli::resolve_socket_path(g));
    json s = c.request({{"cmd", "status"}});
    if (status_json) std::cout << s.dump(2) << "\n";
    else print_status(s);
    std::cout.flush();
    if (auto p = status_problems(s); !p.empty()) throw std::runtime_error(p);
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
