#include "rig/report/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rig::report {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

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

// Where a panel's plot area is and how data map onto it.
struct PanelFrame {
  double ox = 0, oy = 0, ml = 72, mt = 0, pw = 0, ph = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  Ticks tx, ty;
  double X(double v) const { return ox + ml + (v - x0) / (x1 - x0) * pw; }
  double Y(double v) const { return oy + mt + ph - (v - y0) / (y1 - y0) * ph; }
  bool x_inside(double v) const { return v >= x0 - 1e-12 && v <= x1 + 1e-12; }
  bool y_inside(double v) const { return v >= y0 - 1e-12 && v <= y1 + 1e-12; }
};

// The data's range (error bars included, 0 with a zero line), widened where it is empty
// or a single value, then overridden by the axes' fixed limits.
void data_ranges(const Plot& p, Range& rx, Range& ry) {
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      rx.add(s.x[i]);
      const double e = s.y_err.empty() ? 0.0 : std::abs(s.y_err[i]);
      ry.add(s.y[i] - e);
      ry.add(s.y[i] + e);
    }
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

PanelFrame frame_for(const Plot& p, double ox, double oy, double w, double h) {
  PanelFrame f;
  const double mr = 18, mb = 56;
  f.ox = ox;
  f.oy = oy;
  f.mt = p.title.empty() ? 16 : 40 + 14.0 * p.notes.size();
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
  return f;
}

void draw_titles(std::ostringstream& o, const Plot& p, const PanelFrame& f) {
  if (!p.title.empty())
    o << "<text x=\"" << num(f.ox + f.ml + f.pw / 2) << "\" y=\"" << num(f.oy + 22)
      << "\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\">" << xml_escape(p.title) << "</text>\n";
  for (std::size_t i = 0; i < p.notes.size(); ++i)
    o << "<text x=\"" << num(f.ox + f.ml + f.pw / 2) << "\" y=\"" << num(f.oy + 38 + 14.0 * i)
      << "\" text-anchor=\"middle\" font-size=\"11\" fill=\"#444\">" << xml_escape(p.notes[i]) << "</text>\n";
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
  o << "<path class=\"series\" data-label=\"" << xml_escape(s.label) << "\" fill=\"none\" stroke=\""
    << (s.line_width_px > 0 ? xml_escape(s.color) : "none") << "\" stroke-width=\"" << num(s.line_width_px)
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

// Data, clipped to the plot area.
void draw_data(std::ostringstream& o, const Plot& p, const PanelFrame& f, int uid) {
  o << "<clipPath id=\"clip" << uid << "\"><rect x=\"" << num(f.ox + f.ml) << "\" y=\"" << num(f.oy + f.mt)
    << "\" width=\"" << num(f.pw) << "\" height=\"" << num(f.ph) << "\"/></clipPath>\n";
  o << "<g clip-path=\"url(#clip" << uid << ")\">\n";
  for (std::size_t k = 0; k < p.series.size(); ++k) draw_series(o, p.series[k], k, f, uid);
  o << "</g>\n";
}

// Legend (top right, inside the plot area), for the series that have a label.
void draw_legend(std::ostringstream& o, const Plot& p, const PanelFrame& f, int uid) {
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < p.series.size(); ++k)
    if (!p.series[k].label.empty()) shown.push_back(k);
  if (shown.empty()) return;
  std::size_t longest = 0;
  for (auto k : shown) longest = std::max(longest, p.series[k].label.size());
  const double lw = 40 + 6.6 * static_cast<double>(longest), lh = 8 + 17.0 * shown.size();
  const double lx0 = f.ox + f.ml + f.pw - lw - 8, ly0 = f.oy + f.mt + 8;
  o << "<g class=\"legend\" font-size=\"12\">\n<rect x=\"" << num(lx0) << "\" y=\"" << num(ly0) << "\" width=\""
    << num(lw) << "\" height=\"" << num(lh) << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  for (std::size_t j = 0; j < shown.size(); ++j) {
    const auto& s = p.series[shown[j]];
    const double yy = ly0 + 14 + 17.0 * j;
    if (s.line_width_px > 0)
      o << "<line x1=\"" << num(lx0 + 6) << "\" y1=\"" << num(yy - 4) << "\" x2=\"" << num(lx0 + 30) << "\" y2=\""
        << num(yy - 4) << "\" stroke=\"" << xml_escape(s.color) << "\" stroke-width=\""
        << num(std::max(s.line_width_px, 1.5)) << "\""
        << (s.dash.empty() ? "" : " stroke-dasharray=\"" + xml_escape(s.dash) + "\"") << "/>";
    if (s.marker != Marker::none)
      o << "<use xlink:href=\"#m" << uid << "_" << shown[j] << "_shape\" x=\"" << num(lx0 + 18) << "\" y=\""
        << num(yy - 4) << "\"/>";
    o << "<text x=\"" << num(lx0 + 36) << "\" y=\"" << num(yy) << "\">" << xml_escape(s.label) << "</text>\n";
  }
  o << "</g>\n";
}

// One panel at (ox, oy) of size w x h. `uid` keeps marker ids unique per panel.
void render_panel(std::ostringstream& o, const Plot& p, double ox, double oy, double w, double h, int uid) {
  for (const auto& s : p.series) check(s);
  const PanelFrame f = frame_for(p, ox, oy, w, h);
  o << "<g class=\"panel\">\n";
  draw_titles(o, p, f);
  draw_grid(o, p, f);
  draw_axes(o, p, f);
  draw_data(o, p, f, uid);
  draw_legend(o, p, f, uid);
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
  const double top = f.title.empty() ? 0.0 : 36.0;
  const double W = cols * f.panel_width_px, H = top + std::max(rows, 1) * f.panel_height_px;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"" << num(W) << "\" height=\"" << num(H)
    << "\" viewBox=\"0 0 " << num(W) << " " << num(H) << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << num(W) << "\" height=\"" << num(H) << "\" fill=\"white\"/>\n";
  o << "<defs>\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) marker_defs(o, f.panels[i], static_cast<int>(i));
  o << "</defs>\n";
  if (!f.title.empty())
    o << "<text x=\"" << num(W / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"18\" font-weight=\"bold\">"
      << xml_escape(f.title) << "</text>\n";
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
