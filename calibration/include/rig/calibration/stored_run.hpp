#pragma once
// One twin run as the store keeps it (rig::db::SimulationRun), assembled in one place for
// calibrate, validate and replay: what it was run for, the condition and protocol, the
// parameters, the seed, the peaks and the decimated curve. The build id is left empty: the
// store records common::build_id().
#include <cstddef>
#include <optional>
#include <string>

#include "rig/db/records.hpp"
#include "rig/sim/twin.hpp"

namespace rig::calibration {

struct RunContext {
  std::string purpose;               // "calibrate", "validate", "replay"
  std::string texture;
  double water_content_pct = 0;
  db::Id method_id = 0;
  std::string parameters_json;       // sim::TwinParams::to_json() of the run
  std::optional<db::Id> calibration_id;
  std::optional<db::Id> trial_id;    // replay only
  std::size_t curve_points = 800;    // common::decimate to at most this many samples
};

db::SimulationRun simulation_run_record(const RunContext& c, const sim::TwinRun& run);

}  // namespace rig::calibration
