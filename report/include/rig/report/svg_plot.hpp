#pragma once
// A small, dependency-free SVG plotter for SoilRig's figures: x-y line and
// marker series on linear axes with "nice" ticks, axis titles with units, a legend,
// optional error bars, shaded bands and labelled peak marks. Output is standalone SVG 1.1
// that browsers open directly.
//
// Readable as drawn: titles are fitted to their figure (text_fit.hpp: shrunk, then
// wrapped); the legend goes in a corner of the plot area no data, band or peak label
// crosses, else outside the plot area on the right.
//
// Every series is exactly one <path class="series"> element (lines as one polyline path;
// markers drawn by SVG <marker>s at the path's vertices), so a figure can be checked and
// restyled per series.
#include <optional>
#include <string>
#include <vector>

namespace rig::report {

struct Axis {
  std::string title;  // e.g. "Displacement"
  std::string unit;   // e.g. "mm" (shown as "Displacement (mm)")
  std::optional<double> min, max;  // fixed range; otherwise from the data, padded
  std::string label() const { return unit.empty() ? title : title + " (" + unit + ")"; }
};

enum class Marker { none, circle, square, triangle };

struct Series {
  std::string label;            // legend text; empty: not in the legend
  std::vector<double> x, y;
  std::vector<double> y_err;    // optional symmetric error bars (same length as y)
  std::string color = "#1f77b4";
  double line_width_px = 1.5;   // 0: no line (markers only)
  double opacity = 1.0;
  std::string dash;             // SVG stroke-dasharray, e.g. "6 3"
  Marker marker = Marker::none;
};

// A filled band between lo and hi over x (e.g. mean ± SD), drawn under the series.
struct Band {
  std::string label;  // legend text; empty: not in the legend
  std::vector<double> x, lo, hi;
  std::string color = "#888888";
  double opacity = 0.3;
};

// A marked point (a peak): a ring at (x, y) and a label of one or two lines next to it,
// placed where it crosses the fewest data points.
struct PeakMark {
  double x = 0, y = 0;
  std::vector<std::string> label;
  std::string color = "#d62728";
};

enum class LegendPlacement { automatic, outside_right };

struct Plot {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<PeakMark> peaks;
  LegendPlacement legend = LegendPlacement::automatic;
  bool zero_line = false;        // horizontal line at y = 0 (force curves)
  std::vector<std::string> notes;  // small text lines under the title
};

struct Figure {
  std::string title;               // above all panels
  std::vector<Plot> panels;
  int columns = 1;
  double panel_width_px = 640, panel_height_px = 420;
};

// Throws std::invalid_argument for a series whose x, y (or y_err) lengths differ (or a
// band whose x, lo, hi do).
std::string render_svg(const Figure& f);
std::string render_svg(const Plot& p, double width_px = 800, double height_px = 500);

// Ticks at 1, 2, 5 x 10^k spanning [lo, hi] (Heckbert, "Nice numbers for graph labels",
// Graphics Gems 1990); the returned range is widened to whole ticks.
struct Ticks {
  double lo = 0, hi = 1, step = 0.2;
  std::vector<double> values;
};
Ticks nice_ticks(double lo, double hi, int target_count = 6);

// The qualitative palette used for series (Tableau 10, colour-blind friendlier than RGB).
const std::string& palette(std::size_t i);

// XML-escapes & < > " '.
std::string xml_escape(const std::string& s);

}  // namespace rig::report
