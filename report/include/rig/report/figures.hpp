#pragma once
// The figures SoilRig writes, built on svg_plot.hpp:
//  - force-displacement overlay: a measured curve and every seed's simulated curve;
//  - peak force against water content per texture, measured vs simulated (paper Figs. 7
//    and 10), one panel per texture.
#include <optional>
#include <string>
#include <vector>

#include "rig/common/curve.hpp"
#include "rig/report/svg_plot.hpp"

namespace rig::report {

// Force (N) against displacement (mm, depth below the contact point). measured may be
// empty (a simulation-only overlay); each simulated curve is one series labelled
// "seed <n>" (sim_labels overrides).
Plot force_displacement_overlay(const std::string& title, const common::Curve* measured,
                                const std::vector<common::Curve>& simulated,
                                const std::vector<std::string>& sim_labels = {});

// One point of a peak-vs-water plot: mean and SD (SD 0 or absent: no error bar).
struct PeakPoint {
  double water_content_pct = 0;
  double mean_n = 0;
  double sd_n = 0;
};

struct TexturePeaks {
  std::string texture;
  std::vector<PeakPoint> measured;
  std::vector<PeakPoint> simulated;
  std::string measured_label = "measured";
  std::string simulated_label = "DEM (seed mean ± SD)";
};

// quantity: e.g. "Adhesive force" or "Compressive force"; one panel per texture.
Figure peak_vs_water_figure(const std::string& title, const std::string& quantity,
                            const std::vector<TexturePeaks>& textures);

}  // namespace rig::report
