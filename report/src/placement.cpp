#include "placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rig::report::detail {

// Points of a polyline, at most 2 px apart, in pixels (non-finite points lift the pen).
template <typename Visit>
static void walk_polyline(const std::vector<double>& x, const std::vector<double>& y, const PanelFrame& f, Visit&& visit) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double ax = f.X(x[i]), ay = f.Y(y[i]);
    visit(ax, ay);
    if (i + 1 >= x.size() || !std::isfinite(x[i + 1]) || !std::isfinite(y[i + 1])) continue;
    const double bx = f.X(x[i + 1]), by = f.Y(y[i + 1]);
    const int steps = static_cast<int>(std::min(std::hypot(bx - ax, by - ay) / 2.0, 2000.0));
    for (int k = 1; k < steps; ++k) visit(ax + (bx - ax) * k / steps, ay + (by - ay) * k / steps);
  }
}

std::size_t data_hits(const Plot& p, const PanelFrame& f, const Rect& r) {
  std::size_t hits = 0;
  const Rect grown{r.x0 - 5, r.y0 - 5, r.x1 + 5, r.y1 + 5};  // a marker's radius, a line's width
  for (const auto& s : p.series) {
    walk_polyline(s.x, s.y, f, [&](double x, double y) { hits += grown.contains(x, y); });
    for (std::size_t i = 0; i < s.y_err.size(); ++i) {
      const double xx = f.X(s.x[i]), hi = f.Y(s.y[i] + std::abs(s.y_err[i])), lo = f.Y(s.y[i] - std::abs(s.y_err[i]));
      hits += xx >= grown.x0 && xx <= grown.x1 && hi <= grown.y1 && lo >= grown.y0;
    }
  }
  for (const auto& b : p.bands)
    walk_polyline(b.x, b.hi, f, [&](double x, double y_hi) {
      if (x < grown.x0 || x > grown.x1) return;
      // The band's extent at this x (hi's pixel row is above lo's): the nearest lo point.
      double y_lo = y_hi, best = 1e300;
      for (std::size_t i = 0; i < b.x.size(); ++i)
        if (std::abs(f.X(b.x[i]) - x) < best) best = std::abs(f.X(b.x[i]) - x), y_lo = f.Y(b.lo[i]);
      hits += std::min(y_hi, y_lo) <= grown.y1 && std::max(y_hi, y_lo) >= grown.y0;
    });
  return hits;
}

double peak_label_height(const PeakMark& m) { return 1.25 * kPeakPx * m.label.size() + 4; }

// A peak label's box: lines of kPeakPx text beside the mark at (px, py), in quadrant q
// (0 right-above, 1 left-above, 2 right-below, 3 left-below), `gap` px from it vertically.
static Rect peak_label_box(const PeakMark& m, double px, double py, int q, double gap) {
  double w = 0;
  for (const auto& l : m.label) w = std::max(w, text_width_px(l, kPeakPx));
  const double h = peak_label_height(m);
  const double x0 = q % 2 == 0 ? px + 9 : px - 9 - w - 4, y0 = q < 2 ? py - gap - h : py + gap;
  return {x0, y0, x0 + w + 4, y0 + h};
}

std::vector<PlacedPeak> place_peaks(const Plot& p, const PanelFrame& f) {
  std::vector<PlacedPeak> out;
  for (const auto& m : p.peaks) {
    if (!f.x_inside(m.x) || !f.y_inside(m.y)) continue;
    const double px = f.X(m.x), py = f.Y(m.y);
    double best = std::numeric_limits<double>::infinity();
    PlacedPeak chosen{&m, px, py, peak_label_box(m, px, py, 0, kPeakLabelGapPx), false};
    for (double gap : {kPeakLabelGapPx, 30.0, 60.0})
      for (int q = 0; q < 4; ++q) {
        const Rect box = peak_label_box(m, px, py, q, gap);
        const double cost = (box.inside(f.area()) ? 0.0 : 1e6) + static_cast<double>(data_hits(p, f, box));
        if (cost < best) best = cost, chosen = {&m, px, py, box, gap > kPeakLabelGapPx};
      }
    out.push_back(chosen);
  }
  return out;
}

// ---- legend ----

std::vector<LegendEntry> legend_entries(const Plot& p) {
  std::vector<LegendEntry> e;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const auto& s = p.series[k];
    if (s.label.empty()) continue;
    e.push_back({s.label, s.color, s.dash, s.line_width_px, false, s.marker != Marker::none ? static_cast<long>(k) : -1});
  }
  for (const auto& b : p.bands)
    if (!b.label.empty()) e.push_back({b.label, b.color, "", 0, true, -1});
  return e;
}

double legend_width(const std::vector<LegendEntry>& e) {
  double w = 0;
  for (const auto& x : e) w = std::max(w, text_width_px(x.label, kLegendPx));
  return 44 + w;
}
double legend_height(const std::vector<LegendEntry>& e) { return 8 + 17.0 * e.size(); }

std::optional<Rect> legend_corner(const Plot& p, const PanelFrame& f, double lw, double lh,
                                  const std::vector<PlacedPeak>& peaks) {
  const Rect a = f.area();
  const Rect corners[] = {{a.x1 - lw - 8, a.y0 + 8, a.x1 - 8, a.y0 + 8 + lh},
                          {a.x0 + 8, a.y0 + 8, a.x0 + 8 + lw, a.y0 + 8 + lh},
                          {a.x1 - lw - 8, a.y1 - 8 - lh, a.x1 - 8, a.y1 - 8},
                          {a.x0 + 8, a.y1 - 8 - lh, a.x0 + 8 + lw, a.y1 - 8}};
  for (const auto& c : corners) {
    if (c.x0 < a.x0 || c.y0 < a.y0 || c.x1 > a.x1 || c.y1 > a.y1) continue;  // the plot area is smaller than the legend
    bool clear = data_hits(p, f, c) == 0;
    for (const auto& pk : peaks)
      clear = clear && !(pk.box.x0 < c.x1 && pk.box.x1 > c.x0 && pk.box.y0 < c.y1 && pk.box.y1 > c.y0) &&
              !Rect{c.x0 - 7, c.y0 - 7, c.x1 + 7, c.y1 + 7}.contains(pk.px, pk.py);
    if (clear) return c;
  }
  return std::nullopt;
}

}  // namespace rig::report::detail
