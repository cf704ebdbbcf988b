#pragma once
// rigd: one Boost.Asio event loop that owns the rig. The daemon keeps the loop, the start-up
// order, the signals and the wiring; the work is done by objects that each own their state,
// all on this loop's one thread:
//   Instruments    the indicator and stand drivers, their reconnects, the last readings
//   Storage        the store, the sample writer, recovery files, fault injection
//   TrialSession   a trial: start, runner, actions, samples written, end, the retreat
//   MotionSession  `rig stand`, stop/abort, the idle watch; the moves rigd makes itself
//   ControlFrontEnd, WebFrontEnd   requests translated into calls on those; the events out
// Start-up (exceptions on failure), motion first: take the database's instance lock (one
// rigd per database), open the stand's port (exclusively: one rigd per port) and send it
// the stop (a stand left moving by a crashed daemon stops before any slow or failing step),
// then open the database (refusing corrupt/newer ones), mark trials left running by a crash
// as aborted ("daemon restart"), start the writer, serve the control socket, READY=1.
// Instruments may be absent: they are retried every reconnect interval and `rig status`
// says which is connected; a trial starts only when both have answered. Outside a trial
// the stand moves only on `rig stand` or for the retreat above the contact point after an
// aborted trial (one daq::StandMotion at a time); other motion while no trial runs is
// stopped and watched until at rest. On SIGTERM/SIGINT: abort the trial (motion stopped
// first), commit durably, STOPPING=1, confirm the stand at rest (status query, stop
// repeated, at most 1 s), and run() returns. SIGHUP is logged and ignored (no reload:
// restart rigd to apply a new config).
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio.hpp>
#include <memory>

#include "rig/control/config.hpp"
#include "control_front_end.hpp"
#include "events.hpp"
#include "instance_lock.hpp"
#include "instruments.hpp"
#include "motion_session.hpp"
#include "storage.hpp"
#include "ticker.hpp"
#include "trial_session.hpp"
#include "watchdog.hpp"
#include "web_front_end.hpp"

namespace rig::rigd {

// 19 members: 6 methods (with the constructor and destructor), 13 fields.
class Daemon {
 public:
  explicit Daemon(control::Config cfg);  // the objects and their wiring; nothing opened yet
  ~Daemon();
  int run();  // returns the process exit code

 private:
  void start_up();
  void wait_signal();
  void on_signal(int sig);

  control::Config cfg_;
  std::unique_ptr<InstanceLock> lock_;  // held from start-up to exit
  boost::asio::io_context io_;          // before everything that holds a handler on it
  boost::asio::signal_set signals_;
  Watchdog watchdog_;
  Ticker ticker_;
  Events events_;
  Instruments instruments_;
  Storage storage_;
  TrialSession trials_;
  MotionSession motion_;
  ControlFrontEnd control_;
  WebFrontEnd web_;
};

// The whole of main(): parse arguments, load the config, run.
int rigd_main(int argc, char** argv);

}  // namespace rig::rigd
