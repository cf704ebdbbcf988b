// Figures a technician can read: titles inside their figure, legends off the data, peaks
// marked where the curve has them, the replicate band computed as by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "rig/common/analysis.hpp"
#include "rig/report/figures.hpp"
#include "rig/report/series_band.hpp"
#include "rig/report/svg_plot.hpp"
#include "rig/report/text_fit.hpp"

using namespace rig::report;
using rig::common::Curve;
using rig::common::Phase;

namespace {

struct Element {
  std::map<std::string, std::string> attr;
  std::string text;
};

// Every <tag ...> (with its text up to the next '<' for text elements) whose attributes match.
std::vector<Element> elements(const std::string& svg, const std::string& tag) {
  std::vector<Element> out;
  const std::regex open("<" + tag + R"(\s([^>]*?)/?>([^<]*))");
  const std::regex attr(R"re(([-A-Za-z:]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), open); it != std::sregex_iterator(); ++it) {
    Element e;
    const std::string a = (*it)[1];
    for (auto jt = std::sregex_iterator(a.begin(), a.end(), attr); jt != std::sregex_iterator(); ++jt)
      e.attr[(*jt)[1]] = (*jt)[2];
    e.text = (*it)[2];
    out.push_back(std::move(e));
  }
  return out;
}

double num(const Element& e, const std::string& a) { return std::stod(e.attr.at(a)); }

std::string unescape(std::string s) {
  for (auto [from, to] : {std::pair{"&amp;", "&"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}})
    for (auto p = s.find(from); p != std::string::npos; p = s.find(from)) s.replace(p, std::string(from).size(), to);
  return s;
}

// The polylines of a path's d ("M x y L x y ..."), in pixels.
std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& d) {
  std::vector<std::vector<std::pair<double, double>>> out;
  const std::regex cmd(R"(([ML])(-?[0-9.]+) (-?[0-9.]+))");
  for (auto it = std::sregex_iterator(d.begin(), d.end(), cmd); it != std::sregex_iterator(); ++it) {
    if ((*it)[1] == "M" || out.empty()) out.emplace_back();
    out.back().emplace_back(std::stod((*it)[2]), std::stod((*it)[3]));
  }
  return out;
}

struct Box {
  double x0, y0, x1, y1;
};

// Whether the segment a-b crosses the box (Liang-Barsky clipping).
bool segment_hits(std::pair<double, double> a, std::pair<double, double> b, const Box& r) {
  double t0 = 0, t1 = 1;
  const double dx = b.first - a.first, dy = b.second - a.second;
  const double p[] = {-dx, dx, -dy, dy};
  const double q[] = {a.first - r.x0, r.x1 - a.first, a.second - r.y0, r.y1 - a.second};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
  }
  return t0 <= t1;
}

// Every legend box of the SVG against every series and band outline, markers as 10 px boxes.
void expect_legends_clear_of_data(const std::string& svg) {
  const auto boxes = elements(svg, "rect class=\"legend-box\"");
  ASSERT_FALSE(boxes.empty());
  for (const auto& b : boxes) {
    // elements() keyed the tag with its class; x etc. are the rest of the attributes.
    const Box r{num(b, "x"), num(b, "y"), num(b, "x") + num(b, "width"), num(b, "y") + num(b, "height")};
    for (const char* tag : {"path class=\"series\"", "path class=\"band\"", "path class=\"errorbar\""})
      for (const auto& path : elements(svg, tag))
        for (const auto& line : polylines(path.attr.at("d"))) {
          for (std::size_t i = 0; i < line.size(); ++i) {
            const auto [x, y] = line[i];
            EXPECT_FALSE(x > r.x0 - 5 && x < r.x1 + 5 && y > r.y0 - 5 && y < r.y1 + 5)
                << tag << " point " << x << "," << y << " under the legend at " << r.x0 << "," << r.y0;
            if (i + 1 < line.size()) {
              EXPECT_FALSE(segment_hits(line[i], line[i + 1], r)) << tag << " crosses the legend at " << r.x0 << "," << r.y0;
            }
          }
        }
  }
}

TEST(TextFit, ConservativeWidthIsAtLeastDejaVuSans) {
  // DejaVu Sans Book advance widths (em): 'W' 0.989, 'm' 0.974, '0' 0.636, 'i' 0.278.
  EXPECT_GE(text_width_px("W", 10), 9.89);
  EXPECT_GE(text_width_px("m", 10), 9.74);
  EXPECT_GE(text_width_px("0123456789", 10), 63.6);
  EXPECT_GE(text_width_px("R² ±", 10), text_width_px("R  ", 10));  // non-ASCII counted, as one character each
  EXPECT_GT(text_width_px("bold", 16, true), text_width_px("bold", 16));
}

TEST(TextFit, ShrinksThenWrapsWithinTheWidth) {
  const std::string t = "Adhesive force: measured vs DEM (calibration 'paper-500-10seeds', 500 mm/min: R² = 0.997, RMSE = 0.041 N)";
  const auto f = fit_text(t, 460, 18, 12, true);
  EXPECT_GE(f.lines.size(), 2u);
  EXPECT_GE(f.font_px, 12);
  std::string joined;
  for (const auto& l : f.lines) {
    EXPECT_LE(text_width_px(l, f.font_px, true), 460) << l;
    joined += (joined.empty() ? "" : " ") + l;
  }
  EXPECT_EQ(joined, t);  // nothing lost at either end
  const auto short_one = fit_text("Loam", 460, 18, 12, true);
  EXPECT_EQ(short_one.lines, std::vector<std::string>{"Loam"});
  EXPECT_EQ(short_one.font_px, 18);
}

// The single-texture Fig. 7 of a calibration: one 480 px panel under a long title.
TEST(ReadableFigures, LongTitleOnANarrowFigureStaysInsideTheViewBox) {
  TexturePeaks loam{"loam", {{10, 0.5, 0.05}, {15, 1.0, 0.1}, {20, 1.6, 0.1}, {25, 2.16, 0.2}},
                    {{10, 0.55, 0.04}, {15, 0.95, 0.05}, {20, 1.7, 0.08}, {25, 2.1, 0.1}}};
  const std::string title =
      "Adhesive force: measured vs DEM (calibration 'paper-500-10seeds', 500 mm/min: R² = 0.997, RMSE = 0.041 N)";
  const std::string svg = render_svg(peak_vs_water_figure(title, "Adhesive force", {loam}));
  const auto root = elements(svg, "svg");
  ASSERT_EQ(root.size(), 1u);
  const double W = num(root[0], "width");
  EXPECT_EQ(root[0].attr.at("viewBox"), "0 0 " + root[0].attr.at("width") + " " + root[0].attr.at("height"));
  std::string shown;
  for (const char* tag : {"text class=\"figure-title\"", "text class=\"title\""})
    for (const auto& t : elements(svg, tag)) {
      ASSERT_EQ(t.attr.at("text-anchor"), "middle");
      const double half = text_width_px(unescape(t.text), num(t, "font-size"), true) / 2;
      EXPECT_GE(num(t, "x") - half, 0) << t.text;
      EXPECT_LE(num(t, "x") + half, W) << t.text;
      if (std::string(tag).find("figure") != std::string::npos) shown += (shown.empty() ? "" : " ") + unescape(t.text);
    }
  EXPECT_EQ(shown, title);
}

TEST(ReadableFigures, LegendGoesWhereNoDataIs) {
  // Rising data fills the top-right corner (the default place): the legend must move.
  TexturePeaks t{"sandy loam", {{10, 0.2, 0.02}, {15, 0.5, 0.05}, {20, 0.9, 0.1}, {25, 1.3, 0.1}},
                 {{10, 0.25, 0.02}, {15, 0.55, 0.03}, {20, 0.85, 0.05}, {25, 1.35, 0.1}}};
  expect_legends_clear_of_data(render_svg(peak_vs_water_figure("Adhesive force", "Adhesive force", {t})));
  // Data through every corner: the legend goes outside the plot area.
  Plot p;
  p.x = {"x", "", {}, {}};
  p.y = {"y", "", {}, {}};
  Series a, b;
  a.label = "rising";
  b.label = "falling";
  for (int i = 0; i <= 100; ++i) {
    a.x.push_back(i), a.y.push_back(i);
    b.x.push_back(i), b.y.push_back(100 - i);
  }
  p.series = {a, b};
  const std::string svg = render_svg(p, 640, 400);
  expect_legends_clear_of_data(svg);
  const auto box = elements(svg, "rect class=\"legend-box\"").at(0);
  double right = 0;
  for (const auto& path : elements(svg, "path class=\"series\""))
    for (const auto& line : polylines(path.attr.at("d")))
      for (auto [x, y] : line) right = std::max(right, x);
  EXPECT_GT(num(box, "x"), right);
  EXPECT_LE(num(box, "x") + num(box, "width"), 640);
}

// A trial whose peaks are known: F = 2 * depth to 60 N at 30 mm, then -1.5 sin(...) on the
// way out, most tensile at 15 mm.
Curve known_trial() {
  Curve c;
  for (int i = 0; i <= 300; ++i) c.push_back({0, 30.0 * i / 300, 2.0 * 30.0 * i / 300, Phase::penetration});
  for (int i = 0; i <= 300; ++i) {
    const double d = 30.0 - 30.0 * i / 300;
    c.push_back({0, d, -1.5 * std::sin(3.141592653589793 * (30 - d) / 30), Phase::extraction});
  }
  return c;
}

TEST(ReadableFigures, PeaksAreMarkedOnTheCurveAndLabelled) {
  const Curve c = known_trial();
  const auto r = rig::common::analyse(c);
  const std::string svg = render_svg(trial_figure("Trial 1", c, r));
  const auto groups = elements(svg, "g class=\"peak\"");
  const auto rings = elements(svg, "circle class=\"peak-mark\"");
  ASSERT_EQ(groups.size(), 3u);  // whole test: compressive and adhesive; zoom: adhesive
  ASSERT_EQ(rings.size(), 3u);
  EXPECT_DOUBLE_EQ(num(groups[0], "data-x"), 30.0);
  EXPECT_DOUBLE_EQ(num(groups[0], "data-y"), 60.0);
  EXPECT_DOUBLE_EQ(num(groups[1], "data-x"), 15.0);
  EXPECT_NEAR(num(groups[1], "data-y"), -1.5, 1e-12);
  EXPECT_NEAR(num(groups[2], "data-y"), -1.5, 1e-12);
  // Each ring sits on a vertex of a drawn curve (the same pixel).
  for (const auto& ring : rings) {
    char at[64];
    std::snprintf(at, sizeof at, "%.2f %.2f", num(ring, "cx"), num(ring, "cy"));
    bool on_curve = false;
    for (const auto& path : elements(svg, "path class=\"series\""))
      on_curve = on_curve || path.attr.at("d").find(at) != std::string::npos;
    EXPECT_TRUE(on_curve) << "ring at " << at << " is on no curve's vertex";
  }
  EXPECT_NE(svg.find(">60.00 N at 30.0 mm<"), std::string::npos);
  EXPECT_NE(svg.find(">1.500 N at 15.0 mm<"), std::string::npos);
  // The zoom's force axis is the adhesion's scale, not the compression's.
  EXPECT_NE(svg.find(">-2.0<"), std::string::npos);  // -1.5 * 1.5 = -2.25: a -2.0 tick
  expect_legends_clear_of_data(svg);
}

TEST(SeriesBand, MeanAndSdOnTheCommonGridAsByHand) {
  // A: F = depth over 0..10; B: 0 at 0, 10 at 5, 0 at 10; C covers 1..8 only (F = 4).
  Curve a{{0, 0, 0, Phase::penetration}, {0, 10, 10, Phase::penetration}};
  Curve b{{0, 0, 0, Phase::penetration}, {0, 5, 10, Phase::penetration}, {0, 10, 0, Phase::penetration}};
  Curve c{{0, 1, 4, Phase::penetration}, {0, 8, 4, Phase::penetration}, {0, 20, 99, Phase::extraction}};
  const auto band = mean_sd_on_grid({a, b, c}, Phase::penetration, 2.5);
  EXPECT_EQ(band.curves, 3u);
  ASSERT_EQ(band.depth_mm, (std::vector<double>{2.5, 5.0, 7.5}));  // within 1..8, the common range
  // 2.5 mm: 2.5, 5, 4 -> mean 11.5/3; SD by hand: deviations -1.3333, 1.1667, 0.1667.
  EXPECT_NEAR(band.mean_n[0], 11.5 / 3, 1e-12);
  EXPECT_NEAR(band.sd_n[0], std::sqrt((1.3333333333333333 * 1.3333333333333333 + 1.1666666666666667 * 1.1666666666666667 +
                                       0.16666666666666666 * 0.16666666666666666) / 2), 1e-12);
  // 5 mm: 5, 10, 4 -> mean 19/3, SD sqrt(((5-19/3)^2 + (10-19/3)^2 + (4-19/3)^2) / 2) = 3.2146
  EXPECT_NEAR(band.mean_n[1], 19.0 / 3, 1e-12);
  EXPECT_NEAR(band.sd_n[1], 3.2145502536643185, 1e-12);
  // 7.5 mm: 7.5, 5, 4 -> mean 5.5, SD sqrt((4 + 0.25 + 2.25) / 2)
  EXPECT_NEAR(band.mean_n[2], 5.5, 1e-12);
  EXPECT_NEAR(band.sd_n[2], std::sqrt(3.25), 1e-12);
  // One curve: SD 0; none of the phase: empty.
  EXPECT_EQ(mean_sd_on_grid({a}, Phase::penetration, 5).sd_n, (std::vector<double>{0, 0, 0}));
  EXPECT_TRUE(mean_sd_on_grid({a, b}, Phase::extraction, 1).depth_mm.empty());
}

TEST(SeriesBand, EnvelopeIsTheSmallestAndLargestCurveOnTheCommonGrid) {
  // The same three curves as above: A = depth, B = the tent, C = 4 over 1..8.
  Curve a{{0, 0, 0, Phase::penetration}, {0, 10, 10, Phase::penetration}};
  Curve b{{0, 0, 0, Phase::penetration}, {0, 5, 10, Phase::penetration}, {0, 10, 0, Phase::penetration}};
  Curve c{{0, 1, 4, Phase::penetration}, {0, 8, 4, Phase::penetration}, {0, 20, 99, Phase::extraction}};
  const auto e = envelope_on_grid({a, b, c}, Phase::penetration, 2.5);
  EXPECT_EQ(e.curves, 3u);
  ASSERT_EQ(e.depth_mm, (std::vector<double>{2.5, 5.0, 7.5}));
  // 2.5 mm: 2.5, 5, 4; 5 mm: 5, 10, 4; 7.5 mm: 7.5, 5, 4.
  EXPECT_EQ(e.min_n, (std::vector<double>{2.5, 4, 4}));
  EXPECT_EQ(e.max_n, (std::vector<double>{5, 10, 7.5}));
  EXPECT_NEAR(e.mean_n[1], 19.0 / 3, 1e-12);
  EXPECT_EQ(envelope_on_grid({c}, Phase::extraction, 1).curves, 0u);  // one extraction sample: left out
}

TEST(SeriesBand, ReplayOverlayDrawsTheSeedEnvelopeAsOneLabelledBandPerBranch) {
  Curve measured = known_trial(), s1 = known_trial(), s2 = known_trial();
  for (auto& s : s2) s.force_n *= 1.2;
  const auto pen = envelope_on_grid({s1, s2}, Phase::penetration, 0.5);
  const auto ext = envelope_on_grid({s1, s2}, Phase::extraction, 0.5);
  const std::string svg =
      render_svg(replay_overlay("Replay", measured, {s1, s2}, {"DEM seed 1", "DEM seed 2"}, {&pen, &ext}), 960, 600);
  EXPECT_EQ(elements(svg, "path class=\"band\"").size(), 2u);
  EXPECT_LT(svg.find("class=\"band\""), svg.find("class=\"series\""));  // under the curves
  EXPECT_NE(svg.find(">twin seed spread (min–max, 2 seeds)<"), std::string::npos);
  EXPECT_NE(svg.find(">DEM seed mean<"), std::string::npos);
  EXPECT_NE(svg.find(">measured<"), std::string::npos);
  expect_legends_clear_of_data(svg);
}

TEST(SeriesBand, ReplayFigureZoomsTheExtractionToTheAdhesionWithItsBand) {
  Curve measured = known_trial(), s1 = known_trial(), s2 = known_trial();
  for (auto& s : s2) s.force_n *= 1.2;
  const auto pen = envelope_on_grid({s1, s2}, Phase::penetration, 0.5);
  const auto ext = envelope_on_grid({s1, s2}, Phase::extraction, 0.5);
  const auto fig = replay_figure("Replay", measured, {s1, s2}, {"DEM seed 1", "DEM seed 2"}, pen, ext);
  ASSERT_EQ(fig.panels.size(), 2u);
  EXPECT_EQ(fig.panels[0].bands.size(), 2u);
  ASSERT_EQ(fig.panels[1].bands.size(), 1u);
  EXPECT_EQ(fig.panels[1].bands[0].lo, ext.min_n);
  // known_trial's adhesion is 1.5 N, the second seed's 1.8 N: the axis is -1.5 x 1.8 N.
  ASSERT_TRUE(fig.panels[1].y.min.has_value());
  EXPECT_NEAR(*fig.panels[1].y.min, -1.5 * 1.8, 1e-9);
  const std::string svg = render_svg(fig);
  EXPECT_NE(svg.find(">Extraction: the adhesion, force axis zoomed<"), std::string::npos);
  expect_legends_clear_of_data(svg);
}

TEST(SeriesBand, SeriesFigureDrawsTheBandUnderTheReplicatesWithTheLegendOutside) {
  Curve c1 = known_trial(), c2 = known_trial();
  for (auto& s : c2) s.force_n *= 1.1;
  const std::string svg = render_svg(series_figure("Replicates", {{"trial 1", c1}, {"trial 2", c2}}));
  EXPECT_EQ(elements(svg, "path class=\"band\"").size(), 3u);  // penetration, extraction; the zoom's extraction
  EXPECT_LT(svg.find("class=\"band\""), svg.find("class=\"series\""));
  EXPECT_NE(svg.find(">mean ± SD (n = 2)<"), std::string::npos);
  expect_legends_clear_of_data(svg);
}

}  // namespace

namespace {

// The plot areas of an SVG (each panel's frame: the axes' unfilled rectangle).
std::vector<Box> plot_areas(const std::string& svg) {
  std::vector<Box> out;
  for (const auto& r : elements(svg, "rect"))
    if (r.attr.count("fill") && r.attr.at("fill") == "none" && r.attr.count("stroke") && r.attr.at("stroke") == "#222")
      out.push_back({num(r, "x"), num(r, "y"), num(r, "x") + num(r, "width"), num(r, "y") + num(r, "height")});
  return out;
}

}  // namespace

// Peaks at the ends of the force range (a compressive peak of 5 N and an adhesive one of
// 2 N, both round numbers and so the range's last ticks): every ring is whole inside its plot
// area, not cut by the axis, and every label box is inside it too.
TEST(ReadableFigures, APeakAtTheEndOfTheForceRangeIsDrawnWholeInsideThePlotArea) {
  Curve c;
  for (int i = 0; i <= 300; ++i) c.push_back({0, 30.0 * i / 300, 5.0 * i / 300, Phase::penetration});
  for (int i = 0; i <= 300; ++i) {
    const double d = 30.0 - 30.0 * i / 300;
    c.push_back({0, d, -2.0 * std::sin(3.141592653589793 * (30 - d) / 30), Phase::extraction});
  }
  const auto r = rig::common::analyse(c);
  ASSERT_DOUBLE_EQ(r.adhesive_n, 2.0);
  const std::string svg = render_svg(trial_figure("Trial 1", c, r));
  const auto areas = plot_areas(svg);
  ASSERT_EQ(areas.size(), 2u);
  const auto rings = elements(svg, "circle class=\"peak-mark\"");
  ASSERT_EQ(rings.size(), 3u);
  const auto labels = elements(svg, "rect class=\"peak-label-box\"");
  ASSERT_EQ(labels.size(), 3u);
  for (std::size_t i = 0; i < rings.size(); ++i) {
    const double cx = num(rings[i], "cx"), cy = num(rings[i], "cy");
    const double reach = num(rings[i], "r") + num(rings[i], "stroke-width") / 2;
    const Box* area = nullptr;
    for (const auto& a : areas)
      if (cx >= a.x0 && cx <= a.x1 && cy >= a.y0 - reach && cy <= a.y1 + reach) area = &a;
    ASSERT_NE(area, nullptr) << "ring " << i << " at " << cx << "," << cy << " is in no plot area";
    EXPECT_GE(cy - reach, area->y0) << "ring " << i << " cut by the top axis";
    EXPECT_LE(cy + reach, area->y1) << "ring " << i << " cut by the bottom axis";
    EXPECT_GE(cx - reach, area->x0) << "ring " << i << " cut by the left axis";
    EXPECT_LE(cx + reach, area->x1) << "ring " << i << " cut by the right axis";
    const Box label{num(labels[i], "x"), num(labels[i], "y"), num(labels[i], "x") + num(labels[i], "width"),
                    num(labels[i], "y") + num(labels[i], "height")};
    EXPECT_TRUE(label.x0 >= area->x0 && label.x1 <= area->x1 && label.y0 >= area->y0 && label.y1 <= area->y1)
        << "label " << i << " outside its plot area";
  }
}

// A legend wider than the plot area goes outside it, on the right, never across its frame.
TEST(ReadableFigures, ALegendWiderThanThePlotAreaGoesOutsideIt) {
  Plot p;
  p.x = {"Water content", "%", {}, {}};
  p.y = {"Force", "N", {}, {}};
  Series s;
  s.label = "paper-500-deep v1, 40 mm (n = 1, no SD), a long legend";
  s.x = {10};
  s.y = {0.3};
  s.marker = Marker::triangle;
  s.line_width_px = 0;
  p.series.push_back(s);
  const std::string svg = render_svg(p, 420, 300);
  const auto areas = plot_areas(svg);
  ASSERT_EQ(areas.size(), 1u);
  const auto legends = elements(svg, "rect class=\"legend-box\"");
  ASSERT_EQ(legends.size(), 1u);
  const double x0 = num(legends[0], "x"), x1 = x0 + num(legends[0], "width");
  const bool inside = x0 >= areas[0].x0 && x1 <= areas[0].x1;
  EXPECT_TRUE(inside || x0 >= areas[0].x1) << "legend " << x0 << ".." << x1 << " across the plot area's frame "
                                           << areas[0].x0 << ".." << areas[0].x1;
}

// Points alone (measured peaks beside a twin's line): the path has no stroke but a nonzero
// stroke width, which librsvg needs to draw its markers (they vanished at stroke-width 0).
TEST(ReadableFigures, MarkersWithoutALineAreDrawn) {
  Plot p;
  p.x = {"Penetration speed", "mm/min", {}, {}};
  p.y = {"Force", "N", {}, {}};
  Series s;
  s.label = "measured";
  s.x = {50, 500};
  s.y = {49.3, 77.3};
  s.marker = Marker::square;
  s.line_width_px = 0;
  p.series.push_back(s);
  const std::string svg = render_svg(p, 420, 300);
  const auto paths = elements(svg, "path class=\"series\"");
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(paths[0].attr.at("stroke"), "none");
  EXPECT_GT(num(paths[0], "stroke-width"), 0.0);
  EXPECT_EQ(paths[0].attr.count("marker-mid"), 1u);
}
