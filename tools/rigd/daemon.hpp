#pragma once
// rigd: one Boost.Asio event loop that owns the instruments, the trial runner, the
// control socket and the database writer (the one place where daq meets db).
// Start-up (exceptions on failure): open the database (refusing corrupt/newer ones),
// mark trials left running by a crash as aborted ("daemon restart"), start the writer,
// serve the control socket, READY=1. Instruments may be absent: they are retried every
// reconnect interval and `rig status` says which is connected; a trial starts only when
// both have answered. On SIGTERM/SIGINT: abort the trial (motion stopped first), commit
// durably, STOPPING=1, and run() returns.
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "config.hpp"
#include "control_server.hpp"
#include "rig/daq/indicator.hpp"
#include "rig/daq/stand.hpp"
#include "rig/daq/trial_runner.hpp"
#include "rig/db/sample_writer.hpp"
#include "rig/db/store.hpp"

namespace rig::rigd {

class Daemon {
 public:
  explicit Daemon(Config cfg);
  ~Daemon();
  int run();  // returns the process exit code

 private:
  struct ActiveTrial {
    db::Id id = 0;
    std::string method_name;
    daq::TrialRunner runner;
    std::int64_t started_mono_ns = 0;
    std::size_t n_force = 0, n_position = 0;
    std::int64_t last_live_ns = 0;
  };

  // Start-up and shutdown (daemon.cpp).
  void start_up();
  void open_storage();
  void make_instruments();
  void on_signal(int sig);
  void schedule_reconnect();
  void schedule_tick();
  void schedule_watchdog(std::chrono::microseconds half);

  // The instruments (instruments.cpp).
  void try_connect();
  void connect_indicator();
  void connect_stand();
  void on_force(const common::ForceSample& s);
  void on_position(const common::PositionSample& p);
  void on_indicator_fault(const common::Error& e);
  void on_stand_fault(const common::Error& e);
  void on_storage_error(const db::WriteError& e);
  void arm_stop_confirmation();
  void confirm_stopped(const common::PositionSample& p);
  double frame_rate_hz() const;

  // The trial's lifecycle (trial.cpp).
  void feed_runner(const std::function<void(daq::TrialRunner&)>& event);
  void execute_actions();
  void publish_phase_events();
  void finish_trial_if_done();
  std::string start_trial(const StartRequest& r);
  std::optional<std::string> not_ready_to_start() const;
  std::optional<common::TestMethod> method_for_start(const StartRequest& r, std::string& why);
  daq::RunnerConfig runner_config(const common::TestMethod& method, double frame_rate_hz) const;
  std::string instrument_settings_json(const daq::RunnerConfig& rc, double frame_rate_hz) const;
  daq::StandLimits stand_limits_for(const common::TestMethod& method) const;

  // Control requests (control_handlers.cpp).
  std::string handle(const Request& r, ControlSession& s);
  std::string abort_trial(const AbortRequest& a);
  std::string status_json();
  std::string inject(const InjectRequest& in);

  Config cfg_;
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer reconnect_timer_, tick_timer_, watchdog_timer_;
  std::unique_ptr<db::Store> store_;
  std::unique_ptr<db::SampleWriter> writer_;
  std::unique_ptr<daq::Indicator> indicator_;
  std::unique_ptr<daq::Stand> stand_;
  ControlServer control_;
  std::optional<ActiveTrial> trial_;

  bool stopping_ = false;
  bool indicator_connected_ = false, stand_connected_ = false;
  std::string indicator_error_, stand_error_;
  std::string storage_error_;
  std::deque<std::int64_t> frame_times_;
  double last_force_n_ = 0.0, last_travel_mm_ = 0.0;
  bool have_travel_ = false;
  std::int64_t last_position_mono_ns_ = 0;
  struct LastTrial {
    db::Id id = 0;
    std::string status, reason;
    double compressive_n = 0, adhesive_n = 0;
  };
  std::optional<LastTrial> last_trial_;
  // Stop confirmation after a trial (instruments.cpp, arm_stop_confirmation).
  bool confirm_stop_ = false, confirm_have_ref_ = false;
  double confirm_ref_mm_ = 0.0;
  std::int64_t confirm_ref_ns_ = 0, confirm_last_stop_ns_ = 0;
  int confirm_resends_ = 0;
};

// The whole of main(): parse arguments, load the config, run.
int rigd_main(int argc, char** argv);

}  // namespace rig::rigd
