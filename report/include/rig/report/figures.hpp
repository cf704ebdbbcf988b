#pragma once
// The figures SoilRig writes, built on svg_plot.hpp:
//  - force-displacement overlay: a measured curve and every seed's simulated curve, and
//    for a replay the seeds' min/max envelope as a band with their mean;
//  - peak force against water content per texture, measured vs simulated (paper Figs. 7
//    and 10), one panel per texture;
//  - one measured trial: the whole force-depth curve with its compressive and adhesive
//    peaks marked, over an extraction zoom where the adhesion (a fraction of a newton
//    against tens of newtons of compression) can be read;
//  - the replicates of one condition overlaid with their mean ± SD band.
#include <optional>
#include <string>
#include <vector>

#include "rig/common/analysis.hpp"
#include "rig/common/curve.hpp"
#include "rig/report/series_band.hpp"
#include "rig/report/svg_plot.hpp"

namespace rig::report {

// Force (N) against displacement (mm, depth below the contact point). measured may be
// empty (a simulation-only overlay); each simulated curve is one series labelled
// "seed <n>" (sim_labels overrides). The measured curve's peaks (common::analyse) are marked.
Plot force_displacement_overlay(const std::string& title, const common::Curve* measured,
                                const std::vector<common::Curve>& simulated,
                                const std::vector<std::string>& sim_labels = {});

// The overlay above plus, under the curves, each branch's envelope across the seeds as a
// band (labelled once: "twin seed spread (min–max, n seeds)") and its seed mean as a dashed line.
Plot replay_overlay(const std::string& title, const common::Curve& measured, const std::vector<common::Curve>& simulated,
                    const std::vector<std::string>& sim_labels, const std::vector<const DepthEnvelope*>& envelopes);

// A replay's figure: panel 1 the replay_overlay above (the whole stroke), panel 2 the
// extraction alone, the force axis zoomed to the adhesion (-1.5 to +0.75 times the larger of
// the measured adhesive peak and the envelope's most tensile force), with the extraction
// envelope, every seed's extraction, their mean and the measured adhesive peak.
Figure replay_figure(const std::string& title, const common::Curve& measured, const std::vector<common::Curve>& simulated,
                     const std::vector<std::string>& sim_labels, const DepthEnvelope& penetration,
                     const DepthEnvelope& extraction);

// One point of a peak-vs-water plot: mean and SD (SD 0 or absent: no error bar).
struct PeakPoint {
  double water_content_pct = 0;
  double mean_n = 0;
  double sd_n = 0;
};

struct LabelledPeaks {
  std::string label;
  std::vector<PeakPoint> points;
};

struct TexturePeaks {
  std::string texture;
  std::vector<PeakPoint> measured;
  std::vector<PeakPoint> simulated;
  std::string measured_label = "measured";
  std::string simulated_label = "DEM (seed mean ± SD)";
  // Further measured series of the texture (e.g. the lab's trials of another method at the
  // same conditions), each its own line and legend entry.
  std::vector<LabelledPeaks> more_measured{};
};

// quantity: e.g. "Adhesive force" or "Compressive force"; one panel per texture.
Figure peak_vs_water_figure(const std::string& title, const std::string& quantity,
                            const std::vector<TexturePeaks>& textures);

// One trial: panel 1 the whole curve (penetration and extraction) with both peaks marked
// and labelled (value and depth), panel 2 the extraction alone with the force axis zoomed
// to the adhesion (-1.5 to +0.75 times the adhesive peak) and the adhesive peak marked.
// `r` is common::analyse of the same curve (the peaks the trial reports).
Figure trial_figure(const std::string& title, const common::Curve& c, const common::TrialResults& r);

struct Replicate {
  std::string label;  // e.g. "trial 7"
  common::Curve curve;
};

// The replicates of one condition overlaid, with the mean ± SD band of each branch on a
// depth grid of grid_step_mm (series_band.hpp); panel 2 the extraction zoom. The legend
// is outside the plot area. One replicate: its curve alone (no band, no mean).
Figure series_figure(const std::string& title, const std::vector<Replicate>& replicates, double grid_step_mm = 0.1);

}  // namespace rig::report
