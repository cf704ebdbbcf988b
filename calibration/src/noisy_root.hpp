#pragma once
// The noisy 1-D root search shared by the adhesion search (calibration_search.cpp) and the
// compression search (compression_search.cpp): seed means are rough point to point (chaotic
// packings), so steps come from a least-squares line through all evaluations, brackets are
// bisected, and expansion is proportional. Internal to rig_calibration.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace rig::calibration::detail {

struct Point {
  double x = 0;  // the searched variable (|f0| in N, Δγ in J/m², or G in Pa)
  double a = 0;  // the seed-mean response (adhesion or compression), N
};

// A step smaller than 0.2 % of the value (or 1e-4 of the range) is a repeat: the answer
// there is known (common random numbers make a re-run return the same numbers).
inline bool already_tried(const std::vector<Point>& pts, double x, double range) {
  return std::any_of(pts.begin(), pts.end(),
                     [&](const Point& p) { return std::abs(p.x - x) <= std::max(2e-3 * std::abs(x), 1e-4 * range); });
}

// The least-squares line through the points: their means and centred sums.
struct LineFit {
  double mx = 0, ma = 0, sxx = 0, sxa = 0;
  bool defined() const { return sxx > 1e-30; }
  double slope() const { return defined() ? sxa / sxx : 0.0; }
};
inline LineFit least_squares(const std::vector<Point>& pts) {
  LineFit l;
  if (pts.empty()) return l;
  for (const auto& p : pts) l.mx += p.x, l.ma += p.a;
  l.mx /= pts.size();
  l.ma /= pts.size();
  for (const auto& p : pts) l.sxx += (p.x - l.mx) * (p.x - l.mx), l.sxa += (p.x - l.mx) * (p.a - l.ma);
  return l;
}

// Next x from the evaluations so far (adhesion assumed to grow with x overall, but rough
// point to point: chaotic packings):
//  1. the least-squares line through ALL evaluations (averaging the roughness; a two-point
//     secant would chase it), if its slope is positive and its root is a new point inside
//     the current bracket;
//  2. otherwise, with a bracket (an evaluation below and one above the target), bisect the
//     tightest bracket;
//  3. otherwise expand from the extreme evaluation in the needed direction by the
//     proportional model (at least x1.3 / at most /1.3), clamped to [lo, hi].
inline double next_x(const std::vector<Point>& pts, double target, double lo, double hi, double range,
              bool (*tried)(const std::vector<Point>&, double, double)) {
  double below = -1, above = -1;  // tightest bracket: largest x below target, smallest x above
  for (const auto& p : pts) {
    if (p.a < target && (below < 0 || p.x > below)) below = p.x;
    if (p.a >= target && (above < 0 || p.x < above)) above = p.x;
  }
  const bool bracket = below >= 0 && above >= 0 && below < above;
  if (pts.size() >= 2) {
    const LineFit l = least_squares(pts);
    if (l.defined() && l.sxa / l.sxx > 1e-12) {
      const double x = std::clamp(l.mx + (target - l.ma) / (l.sxa / l.sxx), lo, hi);
      const bool inside = !bracket || (x > below && x < above);
      if (inside && !tried(pts, x, range)) return x;
    }
  }
  if (bracket) return 0.5 * (below + above);
  if (below >= 0) {  // everything is below the target: go up from the largest x
    const auto& p = *std::max_element(pts.begin(), pts.end(), [](auto& l, auto& r) { return l.x < r.x; });
    const double f = p.a > 0 ? std::max(target / p.a, 1.3) : 2.0;
    return std::clamp(p.x * f, lo, hi);
  }
  const auto& p = *std::min_element(pts.begin(), pts.end(), [](auto& l, auto& r) { return l.x < r.x; });
  const double f = p.a > 0 ? std::min(target / p.a, 1.0 / 1.3) : 0.5;
  return std::clamp(p.x * f, lo, hi);
}

// A search's answer: the evaluated point of `fit.history` whose `mean` is closest to
// `target`, its relative error, whether it meets the search's tolerance (`close`) and why the
// search stopped (`note`).
template <class Fit, class Evaluation, class Close>
Fit best_of_history(Fit fit, double Evaluation::*mean, double target, Close&& close, std::string note) {
  const auto best = std::min_element(fit.history.begin(), fit.history.end(), [&](const Evaluation& l, const Evaluation& r) {
    return std::abs(l.*mean - target) < std::abs(r.*mean - target);
  });
  fit.best = *best;
  fit.rel_error = (fit.best.*mean - target) / target;
  fit.converged = close(fit.best);
  fit.note = std::move(note);
  return fit;
}

}  // namespace rig::calibration::detail
