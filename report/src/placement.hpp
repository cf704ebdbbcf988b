#pragma once
// Internal to rig::report: where the legend and the peak labels go so that they cover no
// data -- a corner of the plot area no series, error bar, band or peak label crosses, and
// for each peak label the side of its ring with the fewest data points under it.
#include <optional>
#include <string>
#include <vector>

#include "panel_frame.hpp"

namespace rig::report::detail {

// How many drawn data points (series lines and markers, error bars, band area) fall in r.
std::size_t data_hits(const Plot& p, const PanelFrame& f, const Rect& r);

struct PlacedPeak {
  const PeakMark* mark;
  double px, py;
  Rect box;
  bool leader = false;  // the label is away from the ring: a line joins them
};

// The height of a peak's label box (its lines of kPeakPx text).
double peak_label_height(const PeakMark& m);

// Each peak in view, its label inside the plot area where it crosses the fewest data
// points: beside the ring first, then further up or down (ties: the nearest, then quadrant
// order).
std::vector<PlacedPeak> place_peaks(const Plot& p, const PanelFrame& f);

struct LegendEntry {
  std::string label, color, dash;
  double line_width_px = 0;
  bool swatch = false;  // a band: a filled square
  long marker_series = -1;
};

std::vector<LegendEntry> legend_entries(const Plot& p);
double legend_width(const std::vector<LegendEntry>& e);
double legend_height(const std::vector<LegendEntry>& e);

// The emptiest corner of the plot area (no data, band or peak label under the box), or
// nullopt when every corner covers something (the legend then goes outside).
std::optional<Rect> legend_corner(const Plot& p, const PanelFrame& f, double lw, double lh,
                                  const std::vector<PlacedPeak>& peaks);

}  // namespace rig::report::detail
