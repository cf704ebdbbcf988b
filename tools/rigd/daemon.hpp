#pragma once
// rigd: one Boost.Asio event loop that owns the instruments, the trial runner, the
// control socket and the database writer (the one place where daq meets db).
// Start-up (exceptions on failure), motion first: take the database's instance lock (one
// rigd per database), open the stand's port (exclusively: one rigd per port) and send it
// the stop (a stand left moving by a crashed daemon stops before any slow or failing step),
// then open the database (refusing corrupt/newer ones), mark trials left running by a crash
// as aborted ("daemon restart"), start the writer, serve the control socket, READY=1.
// Instruments may be absent: they are retried every reconnect interval and `rig status`
// says which is connected; a trial starts only when both have answered. Outside a trial
// the stand moves only on `rig stand` or for the retreat above the contact point after an
// aborted trial (one daq::StandMotion at a time, stand_control.cpp); other motion while no
// trial runs is stopped and watched until at rest. On SIGTERM/SIGINT:
// abort the trial (motion stopped first), commit durably, STOPPING=1, confirm the stand at
// rest (status query, stop repeated, at most 1 s), and run() returns. SIGHUP is logged and
// ignored (no reload: restart rigd to apply a new config).
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "config.hpp"
#include "control_server.hpp"
#include "web_server.hpp"
#include "instance_lock.hpp"
#include "log_throttle.hpp"
#include "rig/daq/indicator.hpp"
#include "rig/daq/stand.hpp"
#include "rig/daq/stand_motion.hpp"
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
    ActiveTrial(db::Id trial_id, std::string method, daq::TrialRunner r, std::int64_t started_ns)
        : id(trial_id), method_name(std::move(method)), runner(std::move(r)), started_mono_ns(started_ns) {}
    db::Id id = 0;
    std::string method_name;
    daq::TrialRunner runner;
    std::int64_t started_mono_ns = 0;
    std::size_t n_force = 0, n_position = 0;
    std::int64_t last_live_ns = 0;
    std::optional<db::Caller> aborted_by;  // a control client's abort; else rigd itself ends it
    daq::StandLimits stand_limits;         // the stand's own limits now programmed (g/h)
    daq::RunningPeaks peaks;               // for the live display
    std::optional<double> expected_surface_mm;  // travel of the last contact, when one is known
  };

  // Start-up and shutdown (daemon.cpp).
  void start_up();
  void open_storage();
  void make_instruments();
  void stop_stand_first();
  void refuse_impossible_port(const char* section, const std::string& port) const;
  void wait_signal();
  void on_signal(int sig);
  void confirm_rest_then_exit(std::int64_t deadline_ns);
  void finish_shutdown();
  void schedule_reconnect();
  void schedule_tick();
  void arm_tick_timer();
  void tick_if_due(std::int64_t now_ns);
  void schedule_watchdog(std::chrono::microseconds half);

  // The instruments (instruments.cpp).
  void try_connect();
  void connect_indicator();
  common::Status connect_stand();
  void on_force(const common::ForceSample& s);
  void on_position(const common::PositionSample& p);
  void on_indicator_fault(const common::Error& e);
  void on_stand_fault(const common::Error& e);

  // A failing database (storage.cpp).
  void on_storage_error(const db::WriteError& e);
  void write_recovery_file();
  void schedule_recovery_check();
  void check_commit_stall();
  bool storage_stalled() const;
  void import_recovery_files();
  nlohmann::json storage_status() const;

  // The instruments, continued.
  void arm_stop_confirmation();
  void confirm_stopped(const common::PositionSample& p);
  void watch_idle_motion(const common::PositionSample& p);
  double frame_rate_hz() const;

  // The trial's lifecycle (trial.cpp).
  void feed_runner(const std::function<void(daq::TrialRunner&)>& event);
  void execute_actions();
  void publish_phase_events();
  std::string live_sample_event(const ActiveTrial& t, const common::ForceSample& zeroed) const;
  void finish_trial_if_done();
  std::string start_trial(const StartRequest& r, const db::Caller& caller);
  std::optional<std::string> not_ready_to_start() const;
  std::optional<common::TestMethod> method_for_start(const StartRequest& r, std::string& why);
  daq::RunnerConfig runner_config(const common::TestMethod& method, double frame_rate_hz) const;
  std::string instrument_settings_json(const daq::RunnerConfig& rc, double frame_rate_hz) const;
  daq::StandLimits stand_limits_for(const common::TestMethod& method) const;
  static daq::StandLimits stand_limits_around(double lower_mm, double upper_mm);
  void tighten_stand_limits_at_contact();

  // Motion outside a trial: `rig stand ...` and the retreat after an abort (stand_control.cpp).
  std::string stand_request(const StandRequest& r, const db::Caller& caller);
  std::string stand_stop(const db::Caller& caller);
  std::optional<std::string> not_ready_to_move() const;
  std::optional<daq::MotionOrder> order_for(const StandRequest& r, std::string& why, std::string& what) const;
  daq::MotionWatch motion_watch(double tension_limit_n) const;
  std::string begin_motion(const daq::MotionOrder& o, const daq::MotionWatch& w, const std::string& what,
                           double force_offset_n, db::Id retreat_of_trial);
  void feed_motion(const std::function<void(daq::StandMotion&)>& event);
  void finish_motion_if_done();
  void retreat_after_abort(const daq::TrialRunner& r, db::Id trial_id);
  void load_last_contact();
  void audit_stand(const db::Caller& caller, const nlohmann::json& details);

  // The browser view (web_api.cpp).
  void start_web();
  WebApi make_web_api();
  std::filesystem::path web_static_dir() const;
  std::optional<std::string> trial_document(std::int64_t id);
  std::optional<std::string> trial_download(std::int64_t id, const std::string& kind);
  void web_point(std::int64_t mono_ns, double force_n);
  void flush_web_points();
  void publish(const std::string& event_line);  // to the control socket's subscribers and /ws

  // Control requests (control_handlers.cpp).
  std::string handle(const Request& r, ControlSession& s);
  std::string abort_trial(const AbortRequest& a, const db::Caller& caller);
  std::string status_json();
  std::string inject(const InjectRequest& in);

  Config cfg_;
  std::unique_ptr<InstanceLock> lock_;  // held from start-up to exit
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer reconnect_timer_, tick_timer_, watchdog_timer_, shutdown_timer_, recovery_timer_;
  std::unique_ptr<db::Store> store_;
  std::unique_ptr<db::SampleWriter> writer_;
  std::unique_ptr<daq::Indicator> indicator_;
  std::unique_ptr<daq::Stand> stand_;
  ControlServer control_;
  std::unique_ptr<WebServer> web_;
  struct WebPoint {
    double t_s, depth_mm, force_n, travel_mm;
  };
  static constexpr std::int64_t kWebBatchNs = 50'000'000;
  std::vector<WebPoint> web_batch_;
  std::int64_t web_batch_sent_ns_ = 0;
  std::int64_t web_batch_first_unix_ms_ = 0;  // when the batch's oldest point arrived (the browser's latency)
  std::optional<ActiveTrial> trial_;
  struct ActiveMotion {
    std::uint64_t id = 0;
    std::string what;  // "jog -2.00 mm", "retreat after trial 7"
    daq::StandMotion motion;
    double force_offset_n = 0.0;  // subtracted from the raw force (a retreat: its trial's zero)
    db::Id retreat_of_trial = 0;  // 0: a `rig stand` command
  };
  std::optional<ActiveMotion> motion_;
  std::uint64_t next_motion_id_ = 1;
  // The contact point of the last trial that found one (this run, else the database's
  // trials.contact_travel_mm at start-up) and its method's park height above it.
  struct LastContact {
    db::Id trial_id = 0;
    double travel_mm = 0.0, return_height_mm = 10.0;
  };
  std::optional<LastContact> last_contact_;
  LogThrottle stand_timeout_log_;  // a mute stand's reply timeouts: one line per 10 s, counted

  bool stopping_ = false;
  std::int64_t last_tick_ns_ = 0;  // monotonic; the last run of the tick (timer or inline)
  bool indicator_connected_ = false, stand_connected_ = false;
  std::string indicator_error_, stand_error_;
  std::string storage_error_;
  struct Recovery {  // the recovery file of the current storage failure (storage.cpp)
    std::string path, error;
    std::size_t records = 0;
    bool check_armed = false;
  };
  Recovery recovery_;
  std::deque<std::int64_t> frame_times_;
  double last_force_n_ = 0.0, last_travel_mm_ = 0.0;
  bool have_travel_ = false;
  std::int64_t last_position_mono_ns_ = 0;
  struct LastTrial {
    db::Id id = 0;
    std::string status, reason;
    // Empty for a phase the trial did not reach (or results not computed): sent as null.
    std::optional<double> compressive_n, adhesive_n;
  };
  std::optional<LastTrial> last_trial_;
  // Stop confirmation after a trial or any motion seen with no trial (instruments.cpp,
  // arm_stop_confirmation, watch_idle_motion).
  bool confirm_stop_ = false, confirm_have_ref_ = false;
  bool idle_have_ref_ = false;
  double idle_ref_mm_ = 0.0;
  double confirm_ref_mm_ = 0.0;
  std::int64_t confirm_ref_ns_ = 0, confirm_last_stop_ns_ = 0;
  int confirm_resends_ = 0;
};

// The whole of main(): parse arguments, load the config, run.
int rigd_main(int argc, char** argv);

}  // namespace rig::rigd
