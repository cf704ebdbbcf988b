#include "rig/report/figures.hpp"

#include <algorithm>
#include <cstdio>

#include "rig/report/series_band.hpp"

namespace rig::report {
namespace {

// "42.00 N at 30.0 mm": a peak's value and where it was.
std::string peak_text(double force_n, int decimals, double at_mm) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f N at %.1f mm", decimals, force_n, at_mm);
  return b;
}

}  // namespace

Plot force_displacement_overlay(const std::string& title, const common::Curve* measured,
                                const std::vector<common::Curve>& simulated,
                                const std::vector<std::string>& sim_labels) {
  Plot p;
  p.title = title;
  p.x = {"Displacement", "mm", {}, {}};
  p.y = {"Force", "N", {}, {}};
  p.zero_line = true;
  p.notes.push_back("compression positive, adhesion (tension) negative; displacement = depth below contact");
  for (std::size_t k = 0; k < simulated.size(); ++k) {
    Series s;
    s.label = k < sim_labels.size() ? sim_labels[k] : "DEM seed " + std::to_string(k + 1);
    s.color = palette(k + 1);
    s.line_width_px = 1.0;
    s.opacity = 0.8;
    for (const auto& c : simulated[k]) {
      s.x.push_back(c.displacement_mm);
      s.y.push_back(c.force_n);
    }
    p.series.push_back(std::move(s));
  }
  if (measured) {
    Series s;
    s.label = "measured";
    s.color = "#000000";
    s.line_width_px = 2.2;
    for (const auto& c : *measured) {
      s.x.push_back(c.displacement_mm);
      s.y.push_back(c.force_n);
    }
    p.series.push_back(std::move(s));  // drawn last: on top
    const auto r = common::analyse(*measured);
    if (r.has_penetration)
      p.peaks.push_back({r.compressive_at_mm, r.compressive_n, {"measured compressive peak", peak_text(r.compressive_n, 2, r.compressive_at_mm)}, "#1f4e9a"});
    if (r.has_extraction)
      p.peaks.push_back({r.adhesive_at_mm, -r.adhesive_n, {"measured adhesive peak", peak_text(r.adhesive_n, 3, r.adhesive_at_mm)}, "#c0392b"});
  }
  return p;
}

Plot replay_overlay(const std::string& title, const common::Curve& measured, const std::vector<common::Curve>& simulated,
                    const std::vector<std::string>& sim_labels, const std::vector<const DepthEnvelope*>& envelopes) {
  Plot p = force_displacement_overlay(title, &measured, simulated, sim_labels);
  bool first = true;
  for (const auto* e : envelopes) {
    if (!e || e->depth_mm.empty()) continue;
    Band band;
    band.x = e->depth_mm;
    band.lo = e->min_n;
    band.hi = e->max_n;
    band.color = palette(1);
    band.opacity = 0.3;
    Series mean;
    mean.x = e->depth_mm;
    mean.y = e->mean_n;
    mean.color = "#555555";
    mean.line_width_px = 1.6;
    mean.dash = "6 3";
    if (first) {
      band.label = "twin seed spread (min–max, " + std::to_string(e->curves) + " seeds)";
      mean.label = "DEM seed mean";
      first = false;
    }
    p.bands.push_back(std::move(band));
    p.series.insert(p.series.end() - 1, std::move(mean));  // under the measured curve, drawn last
  }
  if (!first) p.notes.push_back("band: the seeds' smallest to largest force on a depth grid, each seed interpolated linearly");
  return p;
}

Figure peak_vs_water_figure(const std::string& title, const std::string& quantity,
                            const std::vector<TexturePeaks>& textures) {
  Figure f;
  f.title = title;
  f.columns = static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(textures.size(), 1), 3));
  f.panel_width_px = 480;
  f.panel_height_px = 400;
  for (const auto& t : textures) {
    Plot p;
    p.title = t.texture;
    p.x = {"Water content (dry basis)", "%", {}, {}};
    p.y = {quantity, "N", 0.0, {}};
    auto series = [](const std::vector<PeakPoint>& pts, const std::string& label, const std::string& color,
                     Marker m, const std::string& dash) {
      Series s;
      s.label = label;
      s.color = color;
      s.marker = m;
      s.dash = dash;
      auto sorted = pts;
      std::sort(sorted.begin(), sorted.end(),
                [](const PeakPoint& a, const PeakPoint& b) { return a.water_content_pct < b.water_content_pct; });
      bool any_sd = false;
      for (const auto& q : sorted) any_sd = any_sd || q.sd_n > 0;
      for (const auto& q : sorted) {
        s.x.push_back(q.water_content_pct);
        s.y.push_back(q.mean_n);
        if (any_sd) s.y_err.push_back(q.sd_n);
      }
      return s;
    };
    if (!t.measured.empty()) p.series.push_back(series(t.measured, t.measured_label, "#222222", Marker::square, ""));
    if (!t.simulated.empty())
      p.series.push_back(series(t.simulated, t.simulated_label, palette(2), Marker::circle, "6 3"));
    for (std::size_t i = 0; i < t.more_measured.size(); ++i)
      p.series.push_back(series(t.more_measured[i].points, t.more_measured[i].label, palette(4 + i), Marker::triangle, ""));
    f.panels.push_back(std::move(p));
  }
  return f;
}

namespace {

// Samples above this many per branch are decimated (each bucket's extremes kept, so the
// peaks stay vertices of the drawn line): a 10-minute extraction at 40 frames/s is 24,000.
constexpr std::size_t kMaxDrawnPoints = 3000;

common::Curve branch_of(const common::Curve& c, bool extraction) {
  common::Curve b;
  for (const auto& s : c) {
    const bool pen = s.phase == common::Phase::penetration || s.phase == common::Phase::hold;
    if (extraction ? s.phase == common::Phase::extraction : pen) b.push_back(s);
  }
  return b.size() > kMaxDrawnPoints ? common::decimate(b, kMaxDrawnPoints) : b;
}

Series line(const common::Curve& c, const std::string& label, const std::string& color, double width_px) {
  Series s;
  s.label = label;
  s.color = color;
  s.line_width_px = width_px;
  for (const auto& p : c) {
    s.x.push_back(p.displacement_mm);
    s.y.push_back(p.force_n);
  }
  return s;
}

std::string fmt(const char* format, double v) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// The force axis of an extraction zoom: the adhesion well below zero, a little above.
Axis zoom_axis(double adhesive_n) {
  const double a = std::max(adhesive_n, 0.05);
  return {"Force", "N", -1.5 * a, 0.75 * a};
}

const Axis kDepthAxis{"Depth below contact", "mm", {}, {}};

// The trial and series figures: the whole stroke above, the extraction zoom below.
Figure whole_and_zoom(const std::string& title, Plot whole, Plot zoom) {
  Figure f;
  f.title = title;
  f.columns = 1;
  f.panel_width_px = 900;
  f.panel_height_px = 420;
  f.panels = {std::move(whole), std::move(zoom)};
  return f;
}

}  // namespace

Figure trial_figure(const std::string& title, const common::Curve& c, const common::TrialResults& r) {
  const auto pen = branch_of(c, false), ext = branch_of(c, true);
  const PeakMark compressive{r.compressive_at_mm, r.compressive_n,
                             {"compressive peak", peak_text(r.compressive_n, 2, r.compressive_at_mm)}, "#1f4e9a"};
  const PeakMark adhesive{r.adhesive_at_mm, -r.adhesive_n, {"adhesive peak", peak_text(r.adhesive_n, 3, r.adhesive_at_mm)},
                          "#c0392b"};
  Plot whole;
  whole.title = "Whole test";
  whole.x = kDepthAxis;
  whole.y = {"Force", "N", {}, {}};
  whole.zero_line = true;
  whole.notes.push_back("compression positive, adhesion (tension) negative");
  whole.series = {line(pen, "penetration", palette(0), 1.8), line(ext, "extraction", palette(1), 1.8)};
  if (r.has_penetration) whole.peaks.push_back(compressive);
  if (r.has_extraction) whole.peaks.push_back(adhesive);

  Plot zoom;
  zoom.title = "Extraction: the adhesion, force axis zoomed";
  zoom.x = kDepthAxis;
  zoom.y = zoom_axis(r.adhesive_n);
  zoom.zero_line = true;
  zoom.notes.push_back("the first part of the pull-out (the cone unloading from compression) is off the top");
  zoom.series = {line(ext, "extraction", palette(1), 1.8)};
  if (r.has_extraction) zoom.peaks.push_back(adhesive);

  return whole_and_zoom(title, std::move(whole), std::move(zoom));
}

namespace {

// One branch's mean ± SD band and its mean line (unlabelled: the caller names them).
std::pair<Band, Series> mean_band(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm) {
  const auto b = mean_sd_on_grid(curves, phase, step_mm);
  Band band;
  band.x = b.depth_mm;
  for (std::size_t i = 0; i < b.depth_mm.size(); ++i) {
    band.lo.push_back(b.mean_n[i] - b.sd_n[i]);
    band.hi.push_back(b.mean_n[i] + b.sd_n[i]);
  }
  Series mean;
  mean.color = "#222222";
  mean.line_width_px = 2.0;
  mean.x = b.depth_mm;
  mean.y = b.mean_n;
  return {band, mean};
}

}  // namespace

Figure replay_figure(const std::string& title, const common::Curve& measured, const std::vector<common::Curve>& simulated,
                     const std::vector<std::string>& sim_labels, const DepthEnvelope& penetration,
                     const DepthEnvelope& extraction) {
  Plot whole = replay_overlay("Whole test", measured, simulated, sim_labels, {&penetration, &extraction});
  Plot zoom;
  zoom.title = "Extraction: the adhesion, force axis zoomed";
  zoom.x = kDepthAxis;
  zoom.zero_line = true;
  zoom.legend = LegendPlacement::outside_right;
  zoom.notes.push_back("the first part of the pull-out (the cone unloading from compression) is off the top");
  const common::TrialResults r = common::analyse(measured);
  double adhesion = r.has_extraction ? r.adhesive_n : 0.0;
  for (double f : extraction.min_n) adhesion = std::max(adhesion, -f);
  zoom.y = zoom_axis(adhesion);
  if (!extraction.depth_mm.empty()) {
    Band band{"twin seed spread (min–max, " + std::to_string(extraction.curves) + " seeds)", extraction.depth_mm, extraction.min_n,
              extraction.max_n, palette(1), 0.3};
    zoom.bands.push_back(std::move(band));
  }
  for (std::size_t k = 0; k < simulated.size(); ++k) {
    Series s = line(branch_of(simulated[k], true), k < sim_labels.size() ? sim_labels[k] : "DEM seed " + std::to_string(k + 1),
                    palette(k + 1), 1.0);
    s.opacity = 0.8;
    zoom.series.push_back(std::move(s));
  }
  if (!extraction.depth_mm.empty()) {
    Series mean{"DEM seed mean", extraction.depth_mm, extraction.mean_n, {}, "#555555", 1.6, 1.0, "6 3"};
    zoom.series.push_back(std::move(mean));
  }
  zoom.series.push_back(line(branch_of(measured, true), "measured", "#000000", 2.2));
  if (r.has_extraction)
    zoom.peaks.push_back({r.adhesive_at_mm, -r.adhesive_n, {"measured adhesive peak", peak_text(r.adhesive_n, 3, r.adhesive_at_mm)},
                          "#c0392b"});
  Figure f = whole_and_zoom(title, std::move(whole), std::move(zoom));
  f.panel_height_px = 460;
  return f;
}

Figure series_figure(const std::string& title, const std::vector<Replicate>& replicates, double grid_step_mm) {
  std::vector<common::Curve> curves;
  for (const auto& r : replicates) curves.push_back(r.curve);
  const std::string n = "n = " + std::to_string(curves.size());
  auto [pen_band, pen_mean] = mean_band(curves, common::Phase::penetration, grid_step_mm);
  auto [ext_band, ext_mean] = mean_band(curves, common::Phase::extraction, grid_step_mm);
  pen_band.label = "mean ± SD (" + n + ")";
  pen_mean.label = "mean";
  double max_adhesion = 0;
  Plot whole, zoom;
  for (std::size_t k = 0; k < replicates.size(); ++k) {
    auto pen = branch_of(replicates[k].curve, false), ext = branch_of(replicates[k].curve, true);
    for (const auto& s : ext) max_adhesion = std::max(max_adhesion, -s.force_n);
    pen.insert(pen.end(), ext.begin(), ext.end());
    whole.series.push_back(line(pen, replicates[k].label, palette(k), 1.0));
    zoom.series.push_back(line(ext, replicates[k].label, palette(k), 1.0));
  }
  whole.x = zoom.x = kDepthAxis;
  whole.y = {"Force", "N", {}, {}};
  whole.zero_line = zoom.zero_line = true;
  whole.legend = zoom.legend = LegendPlacement::outside_right;
  zoom.title = "Extraction: the adhesion, force axis zoomed";
  zoom.y = zoom_axis(max_adhesion);
  if (curves.size() < 2) {  // one replicate: a mean over it would only hide it
    whole.title = "One replicate (" + n + "): no mean ± SD";
    whole.notes.push_back("compression positive, adhesion (tension) negative");
  } else {
    whole.title = "Replicates and their mean ± SD (" + n + ")";
    whole.notes.push_back("mean ± SD on a " + fmt("%g", grid_step_mm) +
                          " mm depth grid, each replicate interpolated linearly; compression positive");
    whole.bands = {pen_band, ext_band};
    whole.series.push_back(pen_mean);
    whole.series.push_back(ext_mean);
    ext_band.label = pen_band.label;
    ext_mean.label = "mean";
    zoom.bands = {ext_band};
    zoom.series.push_back(ext_mean);
  }
  return whole_and_zoom(title, std::move(whole), std::move(zoom));
}

}  // namespace rig::report
