#pragma once
// Internal to rig::report: a panel's plot area and its data-to-pixel mapping, shared by the
// drawing (svg_plot.cpp) and the placement of legends and peak labels (placement.cpp).
#include <cstdio>
#include <string>
#include <vector>

#include "rig/report/svg_plot.hpp"
#include "rig/report/text_fit.hpp"

namespace rig::report::detail {

inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  bool inside(const Rect& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
};

constexpr double kTitlePx = 16, kNotePx = 11, kLegendPx = 12, kPeakPx = 11;
// A peak's ring: its radius and stroke width; its label this far above or below it.
constexpr double kPeakRingPx = 6, kPeakRingStrokePx = 2, kPeakLabelGapPx = 9;

// Where a panel's plot area is, how data map onto it, and its fitted title lines.
struct PanelFrame {
  double ox = 0, oy = 0, ml = 72, mt = 0, pw = 0, ph = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  Ticks tx, ty;
  FittedText title;
  std::vector<FittedText> notes;
  double X(double v) const { return ox + ml + (v - x0) / (x1 - x0) * pw; }
  double Y(double v) const { return oy + mt + ph - (v - y0) / (y1 - y0) * ph; }
  bool x_inside(double v) const { return v >= x0 - 1e-12 && v <= x1 + 1e-12; }
  bool y_inside(double v) const { return v >= y0 - 1e-12 && v <= y1 + 1e-12; }
  Rect area() const { return {ox + ml, oy + mt, ox + ml + pw, oy + mt + ph}; }
};

}  // namespace rig::report::detail
