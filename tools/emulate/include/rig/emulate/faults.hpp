#pragma once
// Faults the emulator injects on request (start-up flags or the control socket), so the
// daemon's framer, timeouts and safety stops can be tested: random bytes between
// frames, frames cut short, frames not sent, bursts, overload, a silent indicator, a
// stand that stops answering or loses stop commands. Unplug/replug are port operations (app/pty_port.hpp).
#include <cstdint>
#include <random>
#include <string>

namespace rig::emulate {

struct FaultSettings {
  double garbage_rate = 0.0;   // probability per frame of 1-8 random bytes before it
  double truncate_rate = 0.0;  // probability per frame of sending only a prefix of it
  double drop_rate = 0.0;      // probability per frame of not sending it at all
  int burst_frames = 0;        // pending: the next transmission sends this many frames back to back
  bool overload = false;       // frames say OL
  bool silence = false;        // the indicator sends nothing (and answers nothing)
  bool stand_mute = false;     // the stand ignores commands and answers nothing; keeps moving
  int ignore_stops = 0;        // pending: the stand ignores this many more stop commands
  void validate() const;       // throws std::invalid_argument naming the key
};

struct FaultCounters {
  std::uint64_t garbage_bytes = 0;
  std::uint64_t truncated = 0;
  std::uint64_t dropped = 0;
};

// The bytes to put on the wire for one frame under the given faults (possibly empty).
std::string mangle_frame(const FaultSettings& f, const std::string& frame, std::mt19937_64& rng,
                         FaultCounters& counters);

}  // namespace rig::emulate
