#include "rig/report/figures.hpp"

#include <algorithm>

namespace rig::report {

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
  }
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
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace rig::report
