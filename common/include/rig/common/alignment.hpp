#pragma once
#include "rig/common/curve.hpp"
#include "rig/common/samples.hpp"

namespace rig::common {

// Force-position alignment. The CI-600A has no position channel, so each
// force sample gets the stand travel linearly interpolated at its host monotonic time
// between the two position readings that bracket it (position readings are timestamped
// when their reply line completes). Before the first / after the last reading the
// nearest reading is held (no extrapolation). Displacement = contact travel - travel
// (depth below the contact point, positive down). Each sample's phase is the last phase
// event at or before its time. Samples in no phase (before the first event) are dropped.
// Time t_s is measured from t0_mono_ns (the contact).
Curve align(const RawTrialData& raw);

// Travel interpolated at one instant (exposed for tests and the live display).
double travel_at(const std::vector<PositionSample>& pos, std::int64_t mono_ns);

}  // namespace rig::common
