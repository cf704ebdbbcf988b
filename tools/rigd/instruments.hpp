#pragma once
// rigd's two instruments: the CI-600A indicator and the ESM303 stand drivers (rig::daq),
// opened and reopened every [daemon] reconnect_interval_ms, their last readings and faults,
// and the stand's stop and rest at shutdown. What the readings mean for a trial or a motion
// is not decided here: each sample and fault goes to the listener (the daemon's wiring
// hands them to the trial session or the motion session). Single-threaded: the daemon's
// io_context thread, as the drivers.
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rig/control/config.hpp"
#include "log_throttle.hpp"
#include "rig/daq/indicator.hpp"
#include "rig/daq/stand.hpp"

namespace rig::rigd {

class Instruments {
 public:
  struct Listener {
    std::function<void(std::int64_t now_ns)> before_force;  // each frame, before it is counted (the inline tick)
    std::function<void(const common::ForceSample&)> force;   // as the indicator sends it (not zeroed)
    std::function<void(const common::PositionSample&)> position;
    // "indicator: ..." or "stand: ..." (not a stand's reply timeout: the runner's own timeout
    // decides when silence is a fault); a faulted stand's port is closed after this returns,
    // so a stop can still go out.
    std::function<void(const std::string& what)> fault;
    std::function<void()> stand_connected;  // opened and told to stop
  };

  // The drivers, not yet open.
  Instruments(boost::asio::io_context& io, const control::Config& cfg);
  void set_listener(Listener l) { listener_ = std::move(l); }

  // Start-up: opens the stand's port and sends the stop. Throws when another process holds
  // the port (another rigd driving it: not ours to stop); an absent stand is retried later.
  void open_stand_first();
  // Opens whichever instrument is not open, again every reconnect interval.
  void start();
  // Shutdown: no more reconnects, the indicator closed; the stand asked whether it moves and
  // told to stop until it says it rests (at most 1 s); then it is closed and `done` runs.
  void shut_down(std::function<void()> done);

  daq::Indicator& indicator() { return *indicator_; }
  daq::Stand& stand() { return *stand_; }
  const daq::Stand& stand() const { return *stand_; }
  void stop_stand();  // stop_now; a failure is logged

  // The last readings. The force is as shown: the raw frame's, or during a trial the
  // zeroed one (show_force).
  double force_n() const { return last_force_n_; }
  void show_force(double force_n) { last_force_n_ = force_n; }
  double travel_mm() const { return last_travel_mm_; }
  // The stand is open and has reported its travel within the last second.
  bool stand_answering(std::int64_t now_ns) const;
  // The indicator is open and has sent a frame within the last second.
  bool indicator_answering(std::int64_t now_ns) const;
  const std::string& stand_error() const { return stand_error_; }
  const std::string& indicator_error() const { return indicator_error_; }
  // Over [daemon] frame_rate_window_ms; 0 until half the window has been seen.
  double frame_rate_hz() const;
  // `status`'s "indicator" and "stand" (control_front_end.cpp's status_json).
  void describe(nlohmann::json& status, std::int64_t now_ns) const;

 private:
  void try_connect();
  void schedule_reconnect();
  void connect_indicator();
  common::Status connect_stand();
  void on_force(const common::ForceSample& s);
  void on_position(const common::PositionSample& p);
  void on_indicator_fault(const common::Error& e);
  void on_stand_fault(const common::Error& e);
  void confirm_rest(std::int64_t deadline_ns, const std::function<void()>& done);
  void close_stand(const std::function<void()>& done);

  const control::Config& cfg_;
  Listener listener_;
  std::unique_ptr<daq::Indicator> indicator_;
  std::unique_ptr<daq::Stand> stand_;
  boost::asio::steady_timer reconnect_timer_, shutdown_timer_;
  bool stopping_ = false;
  std::string indicator_error_, stand_error_;
  LogThrottle stand_timeout_log_;  // a mute stand's reply timeouts: one line per 10 s, counted
  std::deque<std::int64_t> frame_times_;
  double last_force_n_ = 0.0, last_travel_mm_ = 0.0;
  bool have_travel_ = false;
  std::int64_t last_position_mono_ns_ = 0;
};

}  // namespace rig::rigd
