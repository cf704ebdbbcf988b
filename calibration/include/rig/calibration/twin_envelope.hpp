#pragma once
// A replay's whole comparison of a measured curve with the twin's seeds: the seeds'
// min/max envelope and mean on one depth grid per phase (report/series_band.hpp), and the
// RMSE between the measured curve and that seed-mean curve, phase by phase. Pure functions
// of curves; replay.cpp prints and writes what they return.
#include <cstddef>
#include <vector>

#include "rig/common/curve.hpp"
#include "rig/report/series_band.hpp"

namespace rig::calibration {

// Depth grid of the envelope: 0.1 mm, about the distance between two indicator samples at
// 500 mm/min (8.3 mm/s at the CI-600A's 100 samples/s, menu 2102: 0.083 mm), so the grid
// neither smooths the compressive peak away nor invents detail between samples.
inline constexpr double kEnvelopeStep_mm = 0.1;

struct PhaseRmse {
  double rmse_n = 0;       // measured against the seed mean, over the points below
  std::size_t points = 0;  // measured samples of the phase inside the grid's depths
};

// The seeds' envelope and mean per phase, and the measured curve's distance from the mean.
// The hold (the stand stopped at depth: force falling at one displacement) is in neither
// branch: on a displacement grid it is a single point; it is drawn, with the rest of each
// curve, as the seeds' and the measured lines.
struct TwinEnvelope {
  report::DepthEnvelope penetration, extraction;
  PhaseRmse penetration_rmse, extraction_rmse;
};

// RMSE of the measured samples of `phase` against the curve (depth_mm, force_n) (depth
// sorted ascending, as the grid is): the curve is interpolated linearly at each measured
// depth; measured samples outside its depths are not counted (no extrapolation). Fewer
// than two curve points: {0, 0}.
PhaseRmse rmse_against(const common::Curve& measured, common::Phase phase, const std::vector<double>& depth_mm,
                       const std::vector<double>& force_n);

// The envelope of `seeds` on a step_mm grid and the measured curve's RMSE against its mean.
TwinEnvelope twin_envelope(const common::Curve& measured, const std::vector<common::Curve>& seeds,
                           double step_mm = kEnvelopeStep_mm);

}  // namespace rig::calibration
