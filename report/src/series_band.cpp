#include "rig/report/series_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "rig/common/descriptive.hpp"

namespace rig::report {
namespace {

// The branch's (depth, force) points sorted by depth, repeated depths merged into their mean.
std::vector<std::pair<double, double>> branch(const common::Curve& c, common::Phase phase) {
  std::vector<std::pair<double, double>> pts;
  for (const auto& s : c)
    if (s.phase == phase && std::isfinite(s.displacement_mm) && std::isfinite(s.force_n))
      pts.emplace_back(s.displacement_mm, s.force_n);
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<double, double>> merged;
  for (std::size_t i = 0; i < pts.size();) {
    std::size_t j = i;
    double sum = 0;
    while (j < pts.size() && pts[j].first == pts[i].first) sum += pts[j++].second;
    merged.emplace_back(pts[i].first, sum / static_cast<double>(j - i));
    i = j;
  }
  return merged;
}

double interpolate(const std::vector<std::pair<double, double>>& b, double depth) {
  const auto hi = std::lower_bound(b.begin(), b.end(), depth, [](const auto& p, double d) { return p.first < d; });
  if (hi == b.begin()) return hi->second;
  if (hi == b.end()) return b.back().second;
  const auto lo = hi - 1;
  return lo->second + (hi->second - lo->second) * (depth - lo->first) / (hi->first - lo->first);
}

// The grid and every curve's force at each of its depths (forces[k][i]: grid depth k, curve i).
struct GridForces {
  std::vector<double> depth_mm;
  std::vector<std::vector<double>> forces;
  std::size_t curves = 0;
};

GridForces resample_on_grid(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm) {
  if (!(step_mm > 0)) throw std::invalid_argument("resampling on a depth grid: step must be > 0 mm");
  std::vector<std::vector<std::pair<double, double>>> branches;
  double from = -std::numeric_limits<double>::infinity(), to = std::numeric_limits<double>::infinity();
  for (const auto& c : curves) {
    auto b = branch(c, phase);
    if (b.size() < 2) continue;
    from = std::max(from, b.front().first);
    to = std::min(to, b.back().first);
    branches.push_back(std::move(b));
  }
  GridForces g;
  g.curves = branches.size();
  if (branches.empty()) return g;
  // Grid indices, not repeated addition: 0.1 * 300 is 30 exactly, 0.1 added 300 times is not.
  const auto first = static_cast<long>(std::ceil(from / step_mm - 1e-9));
  const auto last = static_cast<long>(std::floor(to / step_mm + 1e-9));
  for (long k = first; k <= last; ++k) {
    const double depth = k * step_mm;
    std::vector<double> at(branches.size());
    for (std::size_t i = 0; i < branches.size(); ++i) at[i] = interpolate(branches[i], depth);
    g.depth_mm.push_back(depth);
    g.forces.push_back(std::move(at));
  }
  return g;
}

}  // namespace

DepthBand mean_sd_on_grid(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm) {
  const auto g = resample_on_grid(curves, phase, step_mm);
  DepthBand band;
  band.curves = g.curves;
  band.depth_mm = g.depth_mm;
  for (const auto& at : g.forces) {
    const auto s = common::summarize(at);
    band.mean_n.push_back(s.mean);
    band.sd_n.push_back(s.sd);
  }
  return band;
}

DepthEnvelope envelope_on_grid(const std::vector<common::Curve>& curves, common::Phase phase, double step_mm) {
  const auto g = resample_on_grid(curves, phase, step_mm);
  DepthEnvelope e;
  e.curves = g.curves;
  e.depth_mm = g.depth_mm;
  for (const auto& at : g.forces) {
    const auto [lo, hi] = std::minmax_element(at.begin(), at.end());
    e.min_n.push_back(*lo);
    e.max_n.push_back(*hi);
    e.mean_n.push_back(common::summarize(at).mean);
  }
  return e;
}

}  // namespace rig::report
