#include "rig/report/svg_plot.hpp"

#include "rig/report/text_fit.hpp"
#include "panel_frame.hpp"
#include "placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace rig::report {
namespace {

using namespace detail;

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

double nice_number(double x) {
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  const double nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

void check(const Series& s) {
  if (s.x.size() != s.y.size())
    throw std::invalid_argument("svg: series '" + s.label + "' has " + std::to_string(s.x.size()) + " x and " +
                                std::to_string(s.y.size()) + " y values");
  if (!s.y_err.empty() && s.y_err.size() != s.y.size())
    throw std::invalid_argument("svg: series '" + s.label + "' has error bars for " +
                                std::to_string(s.y_err.size()) + " of " + std::to_string(s.y.size()) + " points");
}

// The data's range (error bars, bands and peaks included, 0 with a zero line), widened
// where it is empty or a single value, then overridden by the axes' fixed limits.
void data_ranges(const Plot& p, Range& rx, Range& ry) {
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      rx.add(s.x[i]);
      const double e = s.y_err.empty() ? 0.0 : std::abs(s.y_err[i]);
      ry.add(s.y[i] - e);
      ry.add(s.y[i] + e);
    }
  for (const auto& b : p.bands)
    for (std::size_t i = 0; i < b.x.size(); ++i) rx.add(b.x[i]), ry.add(b.lo[i]), ry.add(b.hi[i]);
  for (const auto& m : p.peaks) rx.add(m.x), ry.add(m.y);
  if (p.zero_line) ry.add(0.0);
  if (rx.empty()) rx = {0.0, 1.0};
  if (rx.hi - rx.lo < 1e-12 * std::max(1.0, std::abs(rx.hi))) {  // a single x: give it width
    const double w = rx.lo == 0.0 ? 1.0 : 0.1 * std::abs(rx.lo);
    rx.lo -= w;
    rx.hi += w;
  }
  if (ry.empty()) ry = {0.0, 1.0};
  if (p.x.min) rx.lo = *p.x.min;
  if (p.x.max) rx.hi = *p.x.max;
  if (p.y.min) ry.lo = *p.y.min;
  if (p.y.max) ry.hi = *p.y.max;
}

// Whole ticks added to an automatic force range, below or above, until every peak's ring
// lies inside the plot area and its label fits above or below it: a peak at the end of the
// range (an adhesive peak at a round force is a tick, and so the range's bottom) would have
// its ring cut by the axis. A fixed limit is the caller's and stays.
void make_room_for_peaks(const Plot& p, PanelFrame& f) {
  constexpr int kMaxTicksAdded = 4;
  for (int added = 0; added < kMaxTicksAdded; ++added) {
    const Rect a = f.area();
    const double mid = (a.y0 + a.y1) / 2, ring = kPeakRingPx + kPeakRingStrokePx / 2;
    bool lower = false, upper = false;
    for (const auto& m : p.peaks) {
      if (!f.x_inside(m.x) || !f.y_inside(m.y)) continue;
      const double py = f.Y(m.y), label = kPeakLabelGapPx + peak_label_height(m);
      const bool label_fits = py - label >= a.y0 || py + label <= a.y1;
      lower = lower || py + ring > a.y1 || (!label_fits && py > mid);
      upper = upper || py - ring < a.y0 || (!label_fits && py <= mid);
    }
    lower = lower && !p.y.min;
    upper = upper && !p.y.max;
    if (!lower && !upper) return;
    if (lower) {
      f.ty.lo -= f.ty.step;
      f.ty.values.insert(f.ty.values.begin(), f.ty.lo);
      f.y0 = f.ty.lo;
    }
    if (upper) {
      f.ty.hi += f.ty.step;
      f.ty.values.push_back(f.ty.hi);
      f.y1 = f.ty.hi;
    }
  }
}

// reserve_right: room for a legend outside the plot area.
PanelFrame frame_for(const Plot& p, double ox, double oy, double w, double h, double reserve_right) {
  PanelFrame f;
  const double mr = 18 + reserve_right, mb = 56;
  f.ox = ox;
  f.oy = oy;
  double top = 10;
  if (!p.title.empty()) {
    f.title = fit_text(p.title, w - 16, kTitlePx, 11, true);
    top += 1.25 * f.title.font_px * f.title.lines.size();
  }
  for (const auto& n : p.notes) {
    f.notes.push_back(fit_text(n, w - 16, kNotePx, 9));
    top += 1.3 * f.notes.back().font_px * f.notes.back().lines.size();
  }
  f.mt = p.title.empty() && p.notes.empty() ? 16 : top + 10;
  f.pw = std::max(w - f.ml - mr, 10.0);
  f.ph = std::max(h - f.mt - mb, 10.0);
  Range rx, ry;
  data_ranges(p, rx, ry);
  f.tx = nice_ticks(rx.lo, rx.hi);
  f.ty = nice_ticks(ry.lo, ry.hi);
  // x: a 3 % margin around the data (markers at the ends stay whole); y: whole ticks.
  const double xpad = 0.03 * (rx.hi - rx.lo);
  f.x0 = p.x.min ? *p.x.min : rx.lo - xpad;
  f.x1 = p.x.max ? *p.x.max : rx.hi + xpad;
  f.y0 = p.y.min ? *p.y.min : f.ty.lo;
  f.y1 = p.y.max ? *p.y.max : f.ty.hi;
  make_room_for_peaks(p, f);
  return f;
}

// Fitted lines, centred on x, the first baseline at y.
void draw_lines(std::ostringstream& o, const FittedText& t, double x, double y, const std::string& attrs) {
  for (std::size_t i = 0; i < t.lines.size(); ++i)
    o << "<text x=\"" << num(x) << "\" y=\"" << num(y + 1.25 * t.font_px * i) << "\" text-anchor=\"middle\" font-size=\""
      << num(t.font_px) << "\" " << attrs << ">" << xml_escape(t.lines[i]) << "</text>\n";
}

void draw_titles(std::ostringstream& o, const PanelFrame& f, double w) {
  const double cx = f.ox + w / 2;
  double y = f.oy + 10;
  if (!f.title.lines.empty()) {
    draw_lines(o, f.title, cx, y + f.title.font_px, "class=\"title\" font-weight=\"bold\"");
    y += 1.25 * f.title.font_px * f.title.lines.size();
  }
  for (const auto& n : f.notes) {
    draw_lines(o, n, cx, y + n.font_px, "class=\"note\" fill=\"#444\"");
    y += 1.3 * n.font_px * n.lines.size();
  }
}

void draw_grid(std::ostringstream& o, const Plot& p, const PanelFrame& f) {
  o << "<g class=\"grid\" stroke=\"#e0e0e0\" stroke-width=\"1\">\n";
  for (double v : f.tx.values)
    if (f.x_inside(v))
      o << "<line x1=\"" << num(f.X(v)) << "\" y1=\"" << num(f.Y(f.y0)) << "\" x2=\"" << num(f.X(v)) << "\" y2=\""
        << num(f.Y(f.y1)) << "\"/>\n";
  for (double v : f.ty.values)
    if (f.y_inside(v))
      o << "<line x1=\"" << num(f.X(f.x0)) << "\" y1=\"" << num(f.Y(v)) << "\" x2=\"" << num(f.X(f.x1)) << "\" y2=\""
        << num(f.Y(v)) << "\"/>\n";
  o << "</g>\n";
  if (p.zero_line && f.y0 < 0 && f.y1 > 0)
    o << "<line class=\"zero\" x1=\"" << num(f.X(f.x0)) << "\" y1=\"" << num(f.Y(0)) << "\" x2=\"" << num(f.X(f.x1))
      << "\" y2=\"" << num(f.Y(0)) << "\" stroke=\"#888\" stroke-width=\"1\"/>\n";
}

void draw_axes(std::ostringstream& o, const Plot& p, const PanelFrame& f) {
  o << "<g class=\"axes\" font-size=\"12\" fill=\"#222\">\n";
  o << "<rect x=\"" << num(f.ox + f.ml) << "\" y=\"" << num(f.oy + f.mt) << "\" width=\"" << num(f.pw)
    << "\" height=\"" << num(f.ph) << "\" fill=\"none\" stroke=\"#222\" stroke-width=\"1\"/>\n";
  for (double v : f.tx.values)
    if (f.x_inside(v))
      o << "<line x1=\"" << num(f.X(v)) << "\" y1=\"" << num(f.Y(f.y0)) << "\" x2=\"" << num(f.X(v)) << "\" y2=\""
        << num(f.Y(f.y0) + 5) << "\" stroke=\"#222\"/><text x=\"" << num(f.X(v)) << "\" y=\"" << num(f.Y(f.y0) + 19)
        << "\" text-anchor=\"middle\">" << tick_label(v, f.tx.step) << "</text>\n";
  for (double v : f.ty.values)
    if (f.y_inside(v))
      o << "<line x1=\"" << num(f.X(f.x0) - 5) << "\" y1=\"" << num(f.Y(v)) << "\" x2=\"" << num(f.X(f.x0))
        << "\" y2=\"" << num(f.Y(v)) << "\" stroke=\"#222\"/><text x=\"" << num(f.X(f.x0) - 8) << "\" y=\""
        << num(f.Y(v) + 4) << "\" text-anchor=\"end\">" << tick_label(v, f.ty.step) << "</text>\n";
  o << "<text class=\"xlabel\" x=\"" << num(f.ox + f.ml + f.pw / 2) << "\" y=\"" << num(f.oy + f.mt + f.ph + 44)
    << "\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(p.x.label()) << "</text>\n";
  const double lx = f.ox + 18, ly = f.oy + f.mt + f.ph / 2;
  o << "<text class=\"ylabel\" x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" text-anchor=\"middle\" font-size=\"14\""
    << " transform=\"rotate(-90 " << num(lx) << " " << num(ly) << ")\">" << xml_escape(p.y.label()) << "</text>\n";
  o << "</g>\n";
}

void draw_error_bars(std::ostringstream& o, const Series& s, const PanelFrame& f) {
  o << "<path class=\"errorbar\" fill=\"none\" stroke=\"" << xml_escape(s.color) << "\" stroke-width=\"1\" d=\"";
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    const double e = std::abs(s.y_err[i]), xx = f.X(s.x[i]);
    o << "M" << num(xx) << " " << num(f.Y(s.y[i] - e)) << "V" << num(f.Y(s.y[i] + e)) << "M" << num(xx - 4) << " "
      << num(f.Y(s.y[i] - e)) << "h8M" << num(xx - 4) << " " << num(f.Y(s.y[i] + e)) << "h8";
  }
  o << "\"/>\n";
}

// One series as one <path class="series">; a non-finite point lifts the pen.
void draw_series(std::ostringstream& o, const Series& s, std::size_t k, const PanelFrame& f, int uid) {
  if (!s.y_err.empty()) draw_error_bars(o, s, f);
  // A series of markers alone has no stroke, but a stroke width of 1: librsvg (rsvg-convert,
  // GNOME's viewers) draws no markers on a path of stroke-width 0, so its points vanished.
  o << "<path class=\"series\" data-label=\"" << xml_escape(s.label) << "\" fill=\"none\" stroke=\""
    << (s.line_width_px > 0 ? xml_escape(s.color) : "none") << "\" stroke-width=\""
    << num(s.line_width_px > 0 ? s.line_width_px : 1.0)
    << "\" stroke-linejoin=\"round\"";
  if (s.opacity < 1.0) o << " opacity=\"" << num(s.opacity) << "\"";
  if (!s.dash.empty()) o << " stroke-dasharray=\"" << xml_escape(s.dash) << "\"";
  if (s.marker != Marker::none) {
    const std::string id = std::string("url(#m") + std::to_string(uid) + "_" + std::to_string(k) + ")";
    o << " marker-start=\"" << id << "\" marker-mid=\"" << id << "\" marker-end=\"" << id << "\"";
  }
  o << " d=\"";
  bool pen_down = false;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      pen_down = false;
      continue;
    }
    o << (pen_down ? "L" : "M") << num(f.X(s.x[i])) << " " << num(f.Y(s.y[i]));
    pen_down = true;
  }
  o << "\"/>\n";
}

// A band as one closed <path class="band">: along hi, back along lo.
void draw_band(std::ostringstream& o, const Band& b, const PanelFrame& f) {
  o << "<path class=\"band\" data-label=\"" << xml_escape(b.label) << "\" fill=\"" << xml_escape(b.color)
    << "\" fill-opacity=\"" << num(b.opacity) << "\" stroke=\"none\" d=\"";
  for (std::size_t i = 0; i < b.x.size(); ++i) o << (i ? "L" : "M") << num(f.X(b.x[i])) << " " << num(f.Y(b.hi[i]));
  for (std::size_t i = b.x.size(); i-- > 0;) o << "L" << num(f.X(b.x[i])) << " " << num(f.Y(b.lo[i]));
  if (!b.x.empty()) o << "Z";
  o << "\"/>\n";
}

// Data, clipped to the plot area: bands first, series over them.
void draw_data(std::ostringstream& o, const Plot& p, const PanelFrame& f, int uid) {
  o << "<clipPath id=\"clip" << uid << "\"><rect x=\"" << num(f.ox + f.ml) << "\" y=\"" << num(f.oy + f.mt)
    << "\" width=\"" << num(f.pw) << "\" height=\"" << num(f.ph) << "\"/></clipPath>\n";
  o << "<g clip-path=\"url(#clip" << uid << ")\">\n";
  for (const auto& b : p.bands) draw_band(o, b, f);
  for (std::size_t k = 0; k < p.series.size(); ++k) draw_series(o, p.series[k], k, f, uid);
  o << "</g>\n";
}

void draw_peaks(std::ostringstream& o, const std::vector<PlacedPeak>& peaks) {
  for (const auto& pk : peaks) {
    const auto& m = *pk.mark;
    o << "<g class=\"peak\" data-x=\"" << m.x << "\" data-y=\"" << m.y << "\">\n<circle class=\"peak-mark\" cx=\""
      << num(pk.px) << "\" cy=\"" << num(pk.py) << "\" r=\"" << num(kPeakRingPx) << "\" fill=\"none\" stroke=\""
      << xml_escape(m.color) << "\" stroke-width=\"" << num(kPeakRingStrokePx) << "\"/>\n";
    if (pk.leader) {
      const double lx = pk.box.x0 > pk.px ? pk.box.x0 : pk.box.x1, ly = pk.box.y0 > pk.py ? pk.box.y0 : pk.box.y1;
      o << "<line x1=\"" << num(pk.px) << "\" y1=\"" << num(pk.py) << "\" x2=\"" << num(lx) << "\" y2=\"" << num(ly)
        << "\" stroke=\"" << xml_escape(m.color) << "\" stroke-width=\"0.8\"/>\n";
    }
    o << "<rect class=\"peak-label-box\" x=\"" << num(pk.box.x0) << "\" y=\"" << num(pk.box.y0)
      << "\" width=\"" << num(pk.box.x1 - pk.box.x0) << "\" height=\"" << num(pk.box.y1 - pk.box.y0)
      << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"none\"/>\n";
    for (std::size_t i = 0; i < m.label.size(); ++i)
      o << "<text x=\"" << num(pk.box.x0 + 2) << "\" y=\"" << num(pk.box.y0 + 2 + 1.25 * kPeakPx * (i + 1) - 3)
        << "\" font-size=\"" << num(kPeakPx) << "\" fill=\"" << xml_escape(m.color) << "\">" << xml_escape(m.label[i])
        << "</text>\n";
    o << "</g>\n";
  }
}

void draw_legend(std::ostringstream& o, const std::vector<LegendEntry>& entries, const Rect& r, int uid) {
  o << "<g class=\"legend\" font-size=\"" << num(kLegendPx) << "\">\n<rect class=\"legend-box\" x=\"" << num(r.x0)
    << "\" y=\"" << num(r.y0) << "\" width=\"" << num(r.x1 - r.x0) << "\" height=\"" << num(r.y1 - r.y0)
    << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const auto& e = entries[j];
    const double yy = r.y0 + 14 + 17.0 * j;
    if (e.swatch)
      o << "<rect x=\"" << num(r.x0 + 8) << "\" y=\"" << num(yy - 10) << "\" width=\"20\" height=\"11\" fill=\""
        << xml_escape(e.color) << "\" fill-opacity=\"0.4\"/>";
    if (e.line_width_px > 0)
      o << "<line x1=\"" << num(r.x0 + 6) << "\" y1=\"" << num(yy - 4) << "\" x2=\"" << num(r.x0 + 30) << "\" y2=\""
        << num(yy - 4) << "\" stroke=\"" << xml_escape(e.color) << "\" stroke-width=\""
        << num(std::max(e.line_width_px, 1.5)) << "\""
        << (e.dash.empty() ? "" : " stroke-dasharray=\"" + xml_escape(e.dash) + "\"") << "/>";
    if (e.marker_series >= 0)
      o << "<use xlink:href=\"#m" << uid << "_" << e.marker_series << "_shape\" x=\"" << num(r.x0 + 18) << "\" y=\""
        << num(yy - 4) << "\"/>";
    o << "<text x=\"" << num(r.x0 + 36) << "\" y=\"" << num(yy) << "\">" << xml_escape(e.label) << "</text>\n";
  }
  o << "</g>\n";
}

// One panel at (ox, oy) of size w x h. `uid` keeps marker ids unique per panel. The legend
// goes in an empty corner of the plot area if there is one (and the plot asks for it), else
// outside on the right, the plot area narrowed to make room.
void render_panel(std::ostringstream& o, const Plot& p, double ox, double oy, double w, double h, int uid) {
  for (const auto& s : p.series) check(s);
  for (const auto& b : p.bands)
    if (b.x.size() != b.lo.size() || b.x.size() != b.hi.size())
      throw std::invalid_argument("svg: band '" + b.label + "' has " + std::to_string(b.x.size()) + " x for " +
                                  std::to_string(b.lo.size()) + " lo and " + std::to_string(b.hi.size()) + " hi");
  const auto entries = legend_entries(p);
  const double lw = legend_width(entries), lh = legend_height(entries);
  PanelFrame f = frame_for(p, ox, oy, w, h, 0);
  auto peaks = place_peaks(p, f);
  std::optional<Rect> legend;
  if (!entries.empty() && p.legend == LegendPlacement::automatic) legend = legend_corner(p, f, lw, lh, peaks);
  if (!entries.empty() && !legend) {
    f = frame_for(p, ox, oy, w, h, lw + 12);
    peaks = place_peaks(p, f);
    const Rect a = f.area();
    legend = Rect{a.x1 + 10, a.y0, a.x1 + 10 + lw, a.y0 + lh};
  }
  o << "<g class=\"panel\">\n";
  draw_titles(o, f, w);
  draw_grid(o, p, f);
  draw_axes(o, p, f);
  draw_data(o, p, f, uid);
  draw_peaks(o, peaks);
  if (legend) draw_legend(o, entries, *legend, uid);
  o << "</g>\n";
}

void marker_defs(std::ostringstream& o, const Plot& p, int uid) {
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const auto& s = p.series[k];
    if (s.marker == Marker::none) continue;
    const std::string id = "m" + std::to_string(uid) + "_" + std::to_string(k);
    std::string shape;
    const std::string c = xml_escape(s.color);
    switch (s.marker) {
      case Marker::circle: shape = "<circle cx=\"0\" cy=\"0\" r=\"4\" fill=\"" + c + "\" stroke=\"white\" stroke-width=\"0.8\""; break;
      case Marker::square: shape = "<rect x=\"-3.6\" y=\"-3.6\" width=\"7.2\" height=\"7.2\" fill=\"" + c + "\" stroke=\"white\" stroke-width=\"0.8\""; break;
      case Marker::triangle: shape = "<path d=\"M0 -4.6L4.2 3.2H-4.2Z\" fill=\"" + c + "\" stroke=\"white\" stroke-width=\"0.8\""; break;
      case Marker::none: break;
    }
    // The marker draws the shape centred on each vertex; the same shape (with an id) is
    // reused by the legend.
    o << "<marker id=\"" << id << "\" viewBox=\"-6 -6 12 12\" refX=\"0\" refY=\"0\" markerWidth=\"12\" "
      << "markerHeight=\"12\" markerUnits=\"userSpaceOnUse\" orient=\"0\">" << shape << "/></marker>\n";
    o << "<g id=\"" << id << "_shape\">" << shape << "/></g>\n";
  }
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default: r += c;
    }
  }
  return r;
}

const std::string& palette(std::size_t i) {
  static const std::array<std::string, 10> colors{"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                                  "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return colors[i % colors.size()];
}

Ticks nice_ticks(double lo, double hi, int target_count) {
  Ticks t;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  // Heckbert rounds the range first; stepping the raw range gives finer, still round
  // steps (0..2.16 -> 0.5 rather than 1).
  t.step = nice_number((hi - lo) / std::max(target_count - 1, 1));
  t.lo = std::floor(lo / t.step) * t.step;
  t.hi = std::ceil(hi / t.step) * t.step;
  for (double v = t.lo; v <= t.hi + 0.5 * t.step; v += t.step) t.values.push_back(std::abs(v) < 1e-12 * t.step ? 0.0 : v);
  return t;
}

std::string render_svg(const Figure& f) {
  const int cols = std::max(1, f.columns);
  const int rows = static_cast<int>((f.panels.size() + cols - 1) / cols);
  const double W = cols * f.panel_width_px;
  const FittedText title = fit_text(f.title, W - 20, 18, 12, true);
  const double top = f.title.empty() ? 0.0 : 14.0 + 1.25 * title.font_px * title.lines.size();
  const double H = top + std::max(rows, 1) * f.panel_height_px;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"" << num(W) << "\" height=\"" << num(H)
    << "\" viewBox=\"0 0 " << num(W) << " " << num(H) << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << num(W) << "\" height=\"" << num(H) << "\" fill=\"white\"/>\n";
  o << "<defs>\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) marker_defs(o, f.panels[i], static_cast<int>(i));
  o << "</defs>\n";
  if (!f.title.empty())
    for (std::size_t i = 0; i < title.lines.size(); ++i)
      o << "<text class=\"figure-title\" x=\"" << num(W / 2) << "\" y=\"" << num(6 + 1.25 * title.font_px * (i + 1) - 2)
        << "\" text-anchor=\"middle\" font-size=\"" << num(title.font_px) << "\" font-weight=\"bold\">"
        << xml_escape(title.lines[i]) << "</text>\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    render_panel(o, f.panels[i], c * f.panel_width_px, top + r * f.panel_height_px, f.panel_width_px,
                 f.panel_height_px, static_cast<int>(i));
  }
  o << "</svg>\n";
  return o.str();
}

std::string render_svg(const Plot& p, double width_px, double height_px) {
  Figure f;
  f.panels.push_back(p);
  f.panel_width_px = width_px;
  f.panel_height_px = height_px;
  return render_svg(f);
}

}  // namespace rig::report
