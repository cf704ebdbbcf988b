#pragma once
// The emulated ESM303 stand on its pty: executes the command set on the shared world
// and answers the queries (stand_protocol.hpp).
#include "pty_port.hpp"
#include "rig/emulate/config.hpp"
#include "rig/emulate/faults.hpp"
#include "rig/emulate/stand_protocol.hpp"
#include "world.hpp"

namespace rig::emulate {

class StandDevice {
 public:
  StandDevice(const EmulatorConfig& cfg, World& world, FaultSettings& faults)
      : world_(world), faults_(faults), port_("stand", cfg.stand_link) {}

  PtyPort& port() { return port_; }
  void on_input(double t_s);
  // The stand stops itself at a soft limit even when nobody talks to it.
  void tick(double t_s) { world_.force_at(t_s); }

 private:
  void execute(const StandCommand& c, double t_s);

  World& world_;
  FaultSettings& faults_;  // drop-stops counts down here
  PtyPort port_;
  StandParser parser_;
};

}  // namespace rig::emulate
