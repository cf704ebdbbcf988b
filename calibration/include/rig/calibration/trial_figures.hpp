#pragma once
// Figures of stored trials, drawn from their raw samples aligned (common::align) and
// analysed (common::analyse) as `rig show` reports them: no twin, no calibration.
#include <string>

#include "rig/calibration/workflows.hpp"
#include "rig/db/store.hpp"
#include "rig/report/figures.hpp"

namespace rig::calibration {

// One trial's force-depth curve with its peaks and an extraction zoom. Throws
// std::runtime_error for an unknown trial.
report::Figure stored_trial_figure(db::Store& store, db::Id trial);

// The trials of one measured condition (m.from_trials) overlaid with their mean ± SD.
report::Figure stored_series_figure(db::Store& store, const MeasuredCondition& m);

// "sandy loam, 10 % water, 500 mm/min, paper-500 v1 (30 mm deep)" and a file-name stem
// "sandy-loam_10pct_500mm-min_paper-500-v1" (a reference series: without the method).
std::string condition_title(const MeasuredCondition& m);
std::string condition_stem(const MeasuredCondition& m);

}  // namespace rig::calibration
