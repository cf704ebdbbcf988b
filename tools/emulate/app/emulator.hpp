#pragma once
// rig-emulate's event loop: one thread, poll(2) over the two pty masters, the control
// socket and a signalfd; the A/D and transmit deadlines set the poll timeout.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <poll.h>

#include "control_server.hpp"
#include "indicator_device.hpp"
#include "rig/emulate/config.hpp"
#include "rig/emulate/control_protocol.hpp"
#include "stand_device.hpp"
#include "world.hpp"

namespace rig::emulate {

class Emulator {
 public:
  explicit Emulator(EmulatorConfig cfg);
  ~Emulator();
  // Opens the ports and the control socket, prints the port lines and READY, runs
  // until SIGINT/SIGTERM or the duration. Returns the exit code.
  int run();

 private:
  enum class Round { go_on, stop, failed };
  void block_signals_into_fd();
  void print_ports();
  void plug_ports_due(double t);
  Round poll_once(std::vector<pollfd>& fds);
  double now_s() const;
  std::string on_control(const std::string& line);
  std::string status_json();
  nlohmann::json soil_json();  // the `soil` object of `status`: specimen and law parameters
  std::string specimen_label() const;  // `specimen="sandy loam" water-pct=20` or `specimen=none`
  // The `specimen` command; the reason when it cannot be applied.
  std::optional<std::string> set_specimen(const std::string& texture, double water_pct);
  PtyPort& port_of(Port p);

  EmulatorConfig cfg_;
  FaultSettings faults_;
  World world_;
  IndicatorDevice indicator_;
  StandDevice stand_;
  std::unique_ptr<ControlServer> control_;
  std::chrono::steady_clock::time_point t0_;
  int signal_fd_ = -1;
};

}  // namespace rig::emulate
