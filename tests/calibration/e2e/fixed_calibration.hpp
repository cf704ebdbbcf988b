// A stored calibration with known values, for the plumbing tests of replay and validate:
// loam at 10 and 25 % (Table 10's source), Δγ 0.2 / 0.6 J/m², f0 -0.05 / -0.45 N, applied
// soil-wide, extraction x100 (the tests opt into the unvalidated speed-up). Stored as
// "fixed" and made active.
#pragma once

#include "rig/db/store.hpp"
#include "rig/calibration/calibration_model.hpp"

namespace rig::test {

inline calibration::Calibration store_fixed_loam_calibration(db::Store& store) {
  calibration::Calibration cal;
  cal.name = "fixed";
  cal.penetration_speed_mm_min = 500;
  cal.extraction_speedup = 100;
  cal.applies_to = rig::calibration::ApplyTo::soil;
  for (double w : {10.0, 25.0}) {
    calibration::CalibratedCondition k;
    k.texture = "loam";
    k.water_content_pct = w;
    k.source = "paper Table 10";
    k.surface_energy_j_m2 = w == 10 ? 0.2 : 0.6;
    k.pull_off_force_n = w == 10 ? -0.05 : -0.45;
    cal.conditions.push_back(k);
  }
  calibration::finish(cal);
  store.add_calibration(cal.name, calibration::to_json(cal));
  store.set_active_calibration(cal.name);
  return cal;
}

}  // namespace rig::test
