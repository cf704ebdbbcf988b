// rigd's start-up, shutdown and timers. The instruments are in instruments.cpp, the
// trial's lifecycle in trial.cpp, the control requests in control_handlers.cpp, the
// command line in rigd_main.cpp.
#include "daemon.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "notify.hpp"
#include "rig/common/build_info.hpp"
#include "rig/common/time.hpp"

namespace rig::rigd {

namespace asio = boost::asio;
using common::monotonic_ns_now;
using common::unix_ns_now;

namespace {
constexpr auto kTick = std::chrono::milliseconds(10);  // timeout checks; well under the 50 ms stop budget
}  // namespace

Daemon::Daemon(Config cfg)
    : cfg_(std::move(cfg)),
      signals_(io_, SIGINT, SIGTERM),
      reconnect_timer_(io_),
      tick_timer_(io_),
      watchdog_timer_(io_),
      recovery_timer_(io_),
      control_(io_, [this](const Request& r, ControlSession& s) { return handle(r, s); }) {}

Daemon::~Daemon() = default;

void Daemon::start_up() {
  spdlog::info("rigd {} ({}) config {}", common::version(), common::build_id(), cfg_.source);
  open_storage();
  make_instruments();
  control_.listen(cfg_.socket, cfg_.socket_mode, cfg_.socket_group);
  signals_.async_wait([this](boost::system::error_code ec, int sig) {
    if (!ec) on_signal(sig);
  });
  try_connect();
  if (auto wd = watchdog_interval()) schedule_watchdog(*wd / 2);
  notify("READY=1\nSTATUS=serving " + cfg_.socket);
  spdlog::info("ready: database {}, control socket {}", cfg_.database, cfg_.socket);
}

// The database first: a corrupt or newer database stops start-up with its own message.
void Daemon::open_storage() {
  store_ = std::make_unique<db::Store>(db::Store::open(cfg_.database));
  store_->set_operator("rigd");
  import_recovery_files();  // before the abort below: an imported trial end keeps its own reason
  if (int n = store_->abort_running_trials("daemon restart"); n > 0)
    spdlog::warn("{} trial(s) left running by an earlier daemon marked aborted (daemon restart)", n);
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

void Daemon::on_signal(int sig) {
  spdlog::info("signal {}: stopping", sig);
  stopping_ = true;
  if (trial_) {
    feed_runner([sig](daq::TrialRunner& r) {
      r.abort(sig == SIGTERM ? "daemon stopping (SIGTERM)" : "daemon stopping (SIGINT)", monotonic_ns_now());
    });
  } else if (stand_->is_open()) {
    (void)stand_->stop_now();
  }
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
  indicator_->close();
  stand_->close();
  io_.stop();
}

void Daemon::schedule_reconnect() {
  reconnect_timer_.expires_after(std::chrono::milliseconds(cfg_.reconnect_interval_ms));
  reconnect_timer_.async_wait([this](boost::system::error_code ec) {
    if (!ec) try_connect();
  });
}

// The tick drives the runner's timeouts; it runs only while a trial is on (started with
// the trial, stops with it): an idle daemon wakes only for frames and the watchdog.
void Daemon::schedule_tick() {
  tick_timer_.expires_after(kTick);
  tick_timer_.async_wait([this](boost::system::error_code ec) {
    if (ec || !trial_) return;
    feed_runner([](daq::TrialRunner& r) { r.on_tick(monotonic_ns_now()); });
    check_commit_stall();
    if (trial_) schedule_tick();
  });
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
