#pragma once
// The emulated CI-600A on its pty: A/D sampling of the world's force, stream output at
// the configured interval and line rate, or command mode type 1; with faults.
#include <cstdint>
#include <random>
#include <string>

#include "pty_port.hpp"
#include "rig/emulate/config.hpp"
#include "rig/emulate/faults.hpp"
#include "rig/emulate/indicator_command.hpp"
#include "rig/emulate/indicator_model.hpp"
#include "world.hpp"

namespace rig::emulate {

class IndicatorDevice {
 public:
  IndicatorDevice(const EmulatorConfig& cfg, World& world, FaultSettings& faults);

  PtyPort& port() { return port_; }
  IndicatorModel& model() { return model_; }
  // Runs the A/D and the transmitter up to t_s.
  void tick(double t_s);
  // Reads and answers commands (command mode); input is ignored in stream mode.
  void on_input(double t_s);
  // Earliest time tick() has work to do.
  double next_deadline_s() const;

  double stream_period_s() const { return period_s_; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  const FaultCounters& fault_counters() const { return counters_; }

 private:
  void transmit_frames(double t_s);
  // False when line_check is on and the reader's rate is not the configured one.
  bool line_matches() const;

  const EmulatorConfig& cfg_;
  World& world_;
  FaultSettings& faults_;
  IndicatorModel model_;
  PtyPort port_;
  LineSplitter lines_;
  std::mt19937_64 fault_rng_;
  FaultCounters counters_;
  double adc_period_s_;
  double tx_period_s_;   // interval (or A/D period when the interval is 0)
  double period_s_;      // what the line allows on top of that (line_timing.hpp)
  double next_adc_s_ = 0.0;
  double next_tx_s_ = 0.0;
  double line_free_s_ = 0.0;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace rig::emulate
