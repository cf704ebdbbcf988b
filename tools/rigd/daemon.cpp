// rigd's loop: the objects and their wiring, start-up in its order, the signals and
// shutdown. The command line is in rigd_main.cpp.
#include "daemon.hpp"

#include <spdlog/spdlog.h>

#include <iostream>

#include "notify.hpp"
#include "session_wiring.hpp"
#include "rig/common/build_info.hpp"
#include "rig/daq/serial_port.hpp"

namespace rig::rigd {

namespace {
// A port that can never be a serial port is a configuration error: refused, with the
// reason. One that is only absent (an adapter not plugged in) is a warning: rigd keeps trying.
void refuse_impossible_port(const control::Config& cfg, const char* section, const std::string& port) {
  if (auto why = daq::never_a_serial_port(port))
    throw std::runtime_error(cfg.source + ": [" + section + "] port '" + port + "': " + *why);
}
}  // namespace

// The wiring: the sessions' to the instruments, the tick and the storage (session_wiring.hpp);
// the sessions' events to the control socket, then the browser.
Daemon::Daemon(control::Config cfg)
    : cfg_(std::move(cfg)),
      signals_(io_, SIGINT, SIGTERM, SIGHUP),
      watchdog_(io_),
      ticker_(io_, sessions_active(trials_, motion_), sessions_tick(trials_, motion_)),
      instruments_(io_, cfg_),
      storage_(io_, cfg_),
      trials_(cfg_, instruments_, storage_, motion_, events_, ticker_),
      motion_(cfg_, instruments_, storage_, trials_, events_, ticker_),
      control_(io_, cfg_, instruments_, storage_, trials_, motion_),
      web_(io_, cfg_, instruments_, storage_, trials_, motion_) {
  wire_sessions(instruments_, storage_, trials_, motion_, ticker_);
  events_.add(control_);
  events_.add(web_);
}

Daemon::~Daemon() = default;

// Motion first: the lock (cheap, and it keeps a second rigd off this one's stand), then
// the stand's port and its stop, and only then what can be slow (quick_check of a large
// database) or fail (a corrupt database, a bad socket group): whatever fails after the stop,
// a stand left moving by a crashed daemon has been told to stop.
void Daemon::start_up() {
  spdlog::info("rigd {} ({}) config {}", common::version(), common::build_id(), cfg_.source);
  // The stand's port before anything, the indicator's once the stand is told to stop.
  refuse_impossible_port(cfg_, "stand", cfg_.stand.port);
  try {
    lock_ = std::make_unique<InstanceLock>(cfg_.database, cfg_.socket);
  } catch (const InstanceBusy&) {
    throw;  // another rigd owns this database and its stand: not ours to stop
  } catch (const std::exception&) {
    // A lock file that cannot be made (a read-only or missing folder) still lets the stop
    // out: the stand's port is claimed exclusively, so no other rigd is driving it.
    instruments_.open_stand_first();
    throw;
  }
  instruments_.open_stand_first();
  refuse_impossible_port(cfg_, "indicator", cfg_.indicator.port);
  storage_.open_database();
  trials_.load_last_contact();
  storage_.start_writer();
  control_.listen();
  web_.start();
  wait_signal();
  instruments_.start();
  watchdog_.start();
  notify("READY=1\nSTATUS=serving " + cfg_.socket);
  spdlog::info("ready: database {}, control socket {}", cfg_.database, cfg_.socket);
}

int Daemon::run() {
  try {
    start_up();
  } catch (const std::exception& e) {
    spdlog::critical("start-up failed: {}", e.what());
    std::cerr << "rigd: " << e.what() << "\n";
    return 2;
  }
  io_.run();
  return 0;
}

void Daemon::wait_signal() {
  signals_.async_wait([this](boost::system::error_code ec, int sig) {
    if (!ec) on_signal(sig);
  });
}

// The stop first (the trial's abort stops the stand; with no trial the stand is told to
// stop), then the commit, STOPPING=1, the sockets closed, and the stand confirmed at rest
// before the loop ends.
void Daemon::on_signal(int sig) {
  if (sig == SIGHUP) {
    // No reload: a config change mid-trial would change the limits under a moving stand.
    spdlog::warn("SIGHUP: reload not supported, ignored (restart rigd to apply a new config)");
    return wait_signal();
  }
  spdlog::info("signal {}: stopping", sig);
  const bool had_trial =
      trials_.shut_down(sig == SIGTERM ? "daemon stopping (SIGTERM)" : "daemon stopping (SIGINT)");
  motion_.shut_down(!had_trial);
  storage_.flush_before_exit();
  notify("STOPPING=1");
  ticker_.cancel();
  watchdog_.cancel();
  storage_.shut_down();
  control_.close();
  web_.close();
  instruments_.shut_down([this] { io_.stop(); });
}

}  // namespace rig::rigd
