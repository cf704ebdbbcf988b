#pragma once
#include <cstdint>
#include <vector>

#include "rig/common/phase.hpp"

namespace rig::common {

// Raw samples as the daemon receives them and the database stores them. Every sample
// carries the host's monotonic clock (for alignment and latency) and its wall clock
// (for the record), both in ns.
struct ForceSample {
  std::int64_t mono_ns = 0;
  std::int64_t wall_ns = 0;
  double force_n = 0.0;    // compression positive, as the indicator shows it (after zero)
  bool stable = false;     // "ST" header / lamp bit 6
  bool overload = false;   // "OL" header
  bool net = false;        // "NT" (tare active) rather than "GS"
};

struct PositionSample {
  std::int64_t mono_ns = 0;
  std::int64_t wall_ns = 0;
  double travel_mm = 0.0;  // stand travel as the stand reports it: up positive, down negative
};

// The trial runner's stage changes, stamped on the same monotonic clock.
struct PhaseEvent {
  std::int64_t mono_ns = 0;
  Phase phase = Phase::idle;
};

struct RawTrialData {
  std::vector<ForceSample> force;
  std::vector<PositionSample> position;
  std::vector<PhaseEvent> phases;
  double contact_travel_mm = 0.0;  // stand travel at the detected contact point
  std::int64_t t0_mono_ns = 0;     // time origin of the curve (contact)
};

}  // namespace rig::common
