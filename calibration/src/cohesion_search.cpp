#include "rig/calibration/cohesion_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "noisy_root.hpp"

namespace rig::calibration {
namespace {

using detail::already_tried;
using detail::next_x;
using detail::Point;

bool close_enough(const CompressionEvaluation& e, double target, const CohesionOptions& o) {
  const double err = std::abs(e.compressive_mean_n - target);
  if (err <= o.rel_tol * target) return true;
  const double se = e.seeds > 1 ? e.compressive_sd_n / std::sqrt(static_cast<double>(e.seeds)) : 0.0;
  return e.seeds >= o.noise_stop_min_seeds && err <= o.noise_stop * se;
}

void check_inputs(const std::vector<CalibrationTarget>& targets, const CohesionOptions& o) {
  if (!(std::isfinite(o.bed_pull_off_min_n) && std::isfinite(o.bed_pull_off_max_n) &&
        o.bed_pull_off_min_n <= o.bed_pull_off_max_n && o.bed_pull_off_max_n < 0))
    throw std::invalid_argument("cohesion bounds: need bed-f0-min <= bed-f0-max < 0 (N; a tensile pull-off force)");
  if (o.max_evaluations_per_condition < 1) throw std::invalid_argument("cohesion search: max evaluations must be >= 1");
  if (!(o.rel_tol >= 0 && o.noise_stop >= 0 && o.initial_compression_per_pull_off > 0))
    throw std::invalid_argument("cohesion search: tolerance and noise stop must be >= 0, the initial slope > 0");
  for (const auto& t : targets)
    if (!(t.compressive_n > 0))
      throw std::invalid_argument("cohesion target " + t.texture + " " + std::to_string(t.water_content_pct) +
                                  " %: measured compressive force must be > 0");
}

// One condition: x = |f0_pp| searched in [x_lo, x_hi] within one budget.
class OneCondition {
 public:
  using Progress = std::function<void(const CohesionFit&, const CompressionEvaluation&)>;
  OneCondition(const CalibrationTarget& t, const CohesionOptions& o, const EvaluateCompression& evaluate,
               const Progress& progress)
      : t_(t), o_(o), evaluate_(evaluate), progress_(progress) {
    fit_.target = t;
  }

  CohesionFit run(double x_start, double slope) {
    const double x_lo = -o_.bed_pull_off_max_n, x_hi = -o_.bed_pull_off_min_n, range = x_hi - x_lo;
    std::vector<Point> pts;
    double x = std::clamp(x_start, x_lo, x_hi);
    for (int budget = o_.max_evaluations_per_condition; budget > 0; --budget) {
      const CompressionEvaluation e = evaluate(-x);
      pts.push_back({x, e.compressive_mean_n});
      if (close_enough(e, t_.compressive_n, o_)) return finish("tolerance");
      // First step: the affine model with the carried slope; then the shared noisy step.
      double nx = pts.size() == 1 ? x + (t_.compressive_n - e.compressive_mean_n) / slope
                                  : next_x(pts, t_.compressive_n, x_lo, x_hi, range, &already_tried);
      nx = std::clamp(nx, x_lo, x_hi);
      if (already_tried(pts, nx, range)) {
        const bool at_top = nx >= x_hi * (1 - 1e-9), at_bottom = nx <= x_lo * (1 + 1e-9);
        return finish(at_top || at_bottom ? "f0_pp at bound" : "no progress (step repeats an evaluated point)");
      }
      x = nx;
    }
    return finish("budget");
  }

 private:
  CompressionEvaluation evaluate(double f0_pp) {
    CompressionEvaluation e = evaluate_(t_, f0_pp);
    e.bed_pull_off_force_n = f0_pp;
    fit_.history.push_back(e);
    if (progress_) progress_(fit_, e);
    return e;
  }

  CohesionFit finish(const char* why) {
    const auto best = std::min_element(fit_.history.begin(), fit_.history.end(), [&](const auto& l, const auto& r) {
      return std::abs(l.compressive_mean_n - t_.compressive_n) < std::abs(r.compressive_mean_n - t_.compressive_n);
    });
    fit_.best = *best;
    fit_.rel_error = (best->compressive_mean_n - t_.compressive_n) / t_.compressive_n;
    fit_.converged = close_enough(*best, t_.compressive_n, o_);
    fit_.note = why;
    return std::move(fit_);
  }

  const CalibrationTarget& t_;
  const CohesionOptions& o_;
  const EvaluateCompression& evaluate_;
  const Progress& progress_;
  CohesionFit fit_;
};

// Slope dF/d|f0_pp| of a finished fit (least squares over its history), or 0 if undefined.
double fitted_slope(const CohesionFit& f) {
  std::vector<Point> pts;
  for (const auto& e : f.history) pts.push_back({-e.bed_pull_off_force_n, e.compressive_mean_n});
  return detail::least_squares(pts).slope();
}

}  // namespace

std::vector<CohesionFit> cohesion_search(
    const std::vector<CalibrationTarget>& targets, const CohesionOptions& o, const EvaluateCompression& evaluate,
    const std::function<void(const CohesionFit&, const CompressionEvaluation&)>& progress) {
  check_inputs(targets, o);
  std::vector<CohesionFit> fits(targets.size());
  double slope = o.initial_compression_per_pull_off;
  double x_prev = -o.first_pull_off_n, f_prev = -1;  // the previous answer (none yet: f_prev < 0)
  for (std::size_t i : search_order(targets)) {
    // Start from the previous condition's answer moved along the carried slope to this
    // target (the previous water content's bed is the nearest evidence).
    const double x_start = f_prev < 0 ? x_prev : x_prev + (targets[i].compressive_n - f_prev) / slope;
    CohesionFit fit = OneCondition(targets[i], o, evaluate, progress).run(x_start, slope);
    const double s = fitted_slope(fit);
    if (s > 0.1 * o.initial_compression_per_pull_off && s < 10 * o.initial_compression_per_pull_off) slope = s;
    x_prev = -fit.best.bed_pull_off_force_n;
    f_prev = fit.best.compressive_mean_n;
    fits[i] = std::move(fit);
  }
  return fits;
}

}  // namespace rig::calibration
