// rigd's start-up, shutdown and timers. The instruments are in instruments.cpp, the
// trial's lifecycle in trial.cpp, the control requests in control_handlers.cpp, the
// command line in rigd_main.cpp.
#include "daemon.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "notify.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/serial_port.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/time.hpp"

namespace rig::rigd {

namespace asio = boost::asio;
using common::monotonic_ns_now;
using common::unix_ns_now;

namespace {
constexpr auto kTick = std::chrono::milliseconds(10);  // timeout checks; well under the 50 ms stop budget
constexpr auto kTickFallback = 2 * kTick;              // the timer, when no frame ran the tick inline
}  // namespace

Daemon::Daemon(Config cfg)
    : cfg_(std::move(cfg)),
      signals_(io_, SIGINT, SIGTERM, SIGHUP),
      reconnect_timer_(io_),
      tick_timer_(io_),
      watchdog_timer_(io_),
      shutdown_timer_(io_),
      recovery_timer_(io_),
      control_(io_, [this](const Request& r, ControlSession& s) { return handle(r, s); }) {}

Daemon::~Daemon() = default;

// Motion first: the lock (cheap, and it keeps a second rigd off this one's stand), then
// the stand's port and its stop, and only then what can be slow (quick_check of a large
// database) or fail (a corrupt database, a bad socket group): whatever fails after the stop,
// a stand left moving by a crashed daemon has been told to stop.
void Daemon::start_up() {
  spdlog::info("rigd {} ({}) config {}", common::version(), common::build_id(), cfg_.source);
  // A port that can never be a serial port is a configuration error: refused, with the
  // reason (the stand's before anything, the indicator's once the stand is told to stop).
  // One that is only absent (an adapter not plugged in) is a warning: rigd keeps trying.
  refuse_impossible_port("stand", cfg_.stand.port);
  try {
    lock_ = std::make_unique<InstanceLock>(cfg_.database, cfg_.socket);
  } catch (const InstanceBusy&) {
    throw;  // another rigd owns this database and its stand: not ours to stop
  } catch (const std::exception&) {
    // A lock file that cannot be made (a read-only or missing folder) still lets the stop
    // out: the stand's port is claimed exclusively, so no other rigd is driving it.
    make_instruments();
    stop_stand_first();
    throw;
  }
  make_instruments();
  stop_stand_first();
  refuse_impossible_port("indicator", cfg_.indicator.port);
  open_storage();
  control_.listen(cfg_.socket, cfg_.socket_mode, cfg_.socket_group);
  start_web();
  wait_signal();
  try_connect();
  if (auto wd = watchdog_interval()) schedule_watchdog(*wd / 2);
  notify("READY=1\nSTATUS=serving " + cfg_.socket);
  spdlog::info("ready: database {}, control socket {}", cfg_.database, cfg_.socket);
}

void Daemon::refuse_impossible_port(const char* section, const std::string& port) const {
  if (auto why = daq::never_a_serial_port(port))
    throw std::runtime_error(cfg_.source + ": [" + section + "] port '" + port + "': " + *why);
}

// An absent stand is retried by try_connect; one held by another process (a second rigd
// on the same port) is a refusal: that stand is the other daemon's to stop, not ours.
void Daemon::stop_stand_first() {
  auto st = connect_stand();
  if (!st && st.error().code == daq::errc::port_busy)
    throw std::runtime_error("stand: " + st.error().message + ": is another rigd driving it? Stop that one first");
}

// A corrupt or newer database stops start-up with its own message.
void Daemon::open_storage() {
  store_ = std::make_unique<db::Store>(db::Store::open(cfg_.database));
  store_->set_operator("rigd");
  import_recovery_files();  // before the abort below: an imported trial end keeps its own reason
  if (int n = store_->abort_running_trials("daemon restart"); n > 0)
    spdlog::warn("{} trial(s) left running by an earlier daemon marked aborted (daemon restart)", n);
  load_last_contact();
  db::SampleWriterOptions wo;
  wo.max_latency = std::chrono::milliseconds(cfg_.commit_interval_ms);
  writer_ = std::make_unique<db::SampleWriter>(cfg_.database, wo, [this](const db::WriteError& e) {
    asio::post(io_, [this, e] { on_storage_error(e); });
  });
  std::filesystem::create_directories(cfg_.recovery_dir);
}

// The drivers, not yet open: try_connect opens them, and reopens them after a fault.
void Daemon::make_instruments() {
  daq::IndicatorSettings is;
  is.serial = {cfg_.indicator.port, cfg_.indicator.baud, cfg_.indicator.framing};
  is.format = cfg_.indicator.format;
  is.mode = cfg_.indicator.mode;
  is.device_id = cfg_.indicator.device_id;
  is.poll_interval = std::chrono::milliseconds(cfg_.indicator.poll_interval_ms);
  is.read_hold = std::chrono::milliseconds(cfg_.indicator.read_hold_ms);
  indicator_ = std::make_unique<daq::Indicator>(io_, is);
  indicator_->on_sample([this](const common::ForceSample& s) { on_force(s); });
  indicator_->on_fault([this](const common::Error& e) { on_indicator_fault(e); });

  daq::StandSettings ss;
  ss.serial = {cfg_.stand.port, cfg_.stand.baud, cfg_.stand.framing};
  ss.poll_interval = std::chrono::milliseconds(cfg_.stand.poll_interval_ms);
  stand_ = daq::make_esm303_stand(io_, ss);
  stand_->on_position([this](const common::PositionSample& p) { on_position(p); });
  stand_->on_fault([this](const common::Error& e) { on_stand_fault(e); });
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

void Daemon::on_signal(int sig) {
  if (sig == SIGHUP) {
    // No reload: a config change mid-trial would change the limits under a moving stand.
    spdlog::warn("SIGHUP: reload not supported, ignored (restart rigd to apply a new config)");
    return wait_signal();
  }
  spdlog::info("signal {}: stopping", sig);
  stopping_ = true;
  if (trial_) {
    feed_runner([sig](daq::TrialRunner& r) {
      r.abort(sig == SIGTERM ? "daemon stopping (SIGTERM)" : "daemon stopping (SIGINT)", monotonic_ns_now());
    });
  } else if (stand_->is_open()) {
    (void)stand_->stop_now();  // a manual motion or a retreat too: no more motion while stopping
  }
  motion_.reset();
  if (!writer_->flush_durable(std::chrono::seconds(5))) {
    spdlog::error("could not commit everything before stopping: {} record(s) go to a recovery file", writer_->pending());
    write_recovery_file();
  }
  notify("STOPPING=1");
  reconnect_timer_.cancel();
  tick_timer_.cancel();
  watchdog_timer_.cancel();
  recovery_timer_.cancel();
  control_.close();
  if (web_) web_->close();
  indicator_->close();
  confirm_rest_then_exit(monotonic_ns_now() + 1'000'000'000);
}

// The port is not closed on a stop that may have been lost on the line: rigd asks the stand
// whether it moves (ESM303 'p': U/D/S) and repeats the stop until it answers S, for at most
// 1 s (well inside the unit's TimeoutStopSec).
void Daemon::confirm_rest_then_exit(std::int64_t deadline_ns) {
  if (!stand_->is_open()) return finish_shutdown();
  stand_->request_status([this, deadline_ns](common::Result<daq::StandState> st) {
    if (st && st->motion == daq::StandState::Motion::stopped) {
      spdlog::info("stand: at rest");
      return finish_shutdown();
    }
    if (monotonic_ns_now() >= deadline_ns) {
      spdlog::error("stand: not confirmed at rest within 1 s of the stop ({}): closing it anyway",
                    st ? "it reports motion" : st.error().message);
      return finish_shutdown();
    }
    if (st) spdlog::warn("stand: still moving after the stop: stop sent again");
    if (!stand_->is_open()) return finish_shutdown();
    if (auto s = stand_->stop_now(); !s) spdlog::error("stand: stop failed: {}", s.error().message);
    shutdown_timer_.expires_after(std::chrono::milliseconds(20));
    shutdown_timer_.async_wait([this, deadline_ns](boost::system::error_code) { confirm_rest_then_exit(deadline_ns); });
  });
}

void Daemon::finish_shutdown() {
  shutdown_timer_.cancel();
  stand_->close();
  io_.stop();
}

void Daemon::schedule_reconnect() {
  reconnect_timer_.expires_after(std::chrono::milliseconds(cfg_.reconnect_interval_ms));
  reconnect_timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec) try_connect();
  });
}

// The tick drives the runner's and the stand motion's timeouts; it runs only while a trial
// or a motion is on (started with it, stops after it): an idle daemon wakes only for frames
// and the watchdog. While frames arrive (200/s) the tick runs inline from on_force every
// kTick (tick_if_due), and the timer is only the fallback for a silent indicator, armed
// kTickFallback after the last tick: half the event-loop wake-ups of a 10 ms timer, and a
// timeout still seen within 20 ms. Re-arming it cancels the pending wait (that callback
// gets an error).
void Daemon::schedule_tick() {
  last_tick_ns_ = monotonic_ns_now();
  arm_tick_timer();
}

void Daemon::arm_tick_timer() {
  tick_timer_.expires_at(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(last_tick_ns_)) + kTickFallback);
  tick_timer_.async_wait([this](boost::system::error_code ec) {
    if (ec || (!trial_ && !motion_)) return;
    tick_if_due(monotonic_ns_now());
    if (trial_ || motion_) arm_tick_timer();
  });
}

void Daemon::tick_if_due(std::int64_t now_ns) {
  if ((!trial_ && !motion_) || now_ns - last_tick_ns_ < std::chrono::nanoseconds(kTick).count()) return;
  last_tick_ns_ = now_ns;
  feed_runner([now_ns](daq::TrialRunner& r) { r.on_tick(now_ns); });
  if (trial_) check_commit_stall();
  feed_motion([now_ns](daq::StandMotion& m) { m.on_tick(now_ns); });
}

void Daemon::schedule_watchdog(std::chrono::microseconds half) {
  // Petted from the event loop itself: if the loop stalls, systemd stops hearing from us.
  notify("WATCHDOG=1");
  watchdog_timer_.expires_after(half);
  watchdog_timer_.async_wait([this, half](boost::system::error_code ec) {
    if (!ec) schedule_watchdog(half);
  });
}

}  // namespace rig::rigd
