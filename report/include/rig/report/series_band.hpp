#pragma once
// The mean ± SD, and the min/max envelope, of replicate force-displacement curves (lab
// replicates, or the twin's seeds): each curve's branch (penetration or extraction)
// resampled on one depth grid, then summarized per grid depth.
#include <vector>

#include "rig/common/curve.hpp"

namespace rig::report {

struct DepthBand {
  std::vector<double> depth_mm, mean_n, sd_n;  // sd: sample SD (n - 1), 0 for one curve
  std::size_t curves = 0;                      // how many replicates each grid depth averages
};

// The grid: multiples of step_mm over the depths every curve's branch covers (the largest
// first depth to the smallest last depth), so each grid point averages all replicates and
// none is extrapolated. Each curve's force at a grid depth is linearly interpolated between
// its two samples of that phase that bracket the depth (samples sorted by depth; samples at
// one depth, where the stand reported the same travel twice, count as their mean force).
// A curve with fewer than two samples of the phase is left out. Empty when no depth is
// common to them.
DepthBand mean_sd_on_grid(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm);

struct DepthEnvelope {
  std::vector<double> depth_mm, min_n, max_n, mean_n;  // per grid depth, across the curves
  std::size_t curves = 0;
};

// The same grid and interpolation as mean_sd_on_grid; per grid depth the smallest, the
// largest and the mean force of the curves (the band every curve stays inside).
DepthEnvelope envelope_on_grid(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm);

}  // namespace rig::report
