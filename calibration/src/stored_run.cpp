#include "rig/calibration/stored_run.hpp"

#include "rig/common/curve.hpp"

namespace rig::calibration {

db::SimulationRun simulation_run_record(const RunContext& c, const sim::TwinRun& run) {
  db::SimulationRun sr;
  sr.trial_id = c.trial_id;
  sr.calibration_id = c.calibration_id;
  sr.purpose = c.purpose;
  sr.texture = c.texture;
  sr.water_content_pct = c.water_content_pct;
  sr.method_id = c.method_id;
  sr.parameters_json = c.parameters_json;
  sr.seed = run.seed;
  sr.wall_s = run.wall_s;
  sr.compressive_n = run.peaks.compressive_n;
  sr.adhesive_n = run.peaks.adhesive_n;
  sr.curve = common::decimate(run.curve, c.curve_points);
  return sr;
}

}  // namespace rig::calibration
