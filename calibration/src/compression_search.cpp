#include "rig/calibration/compression_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "noisy_root.hpp"

namespace rig::calibration {
namespace {

using detail::already_tried;
using detail::next_x;
using detail::Point;

bool close_enough(const CompressionEvaluation& e, double target, const CompressionOptions& o) {
  const double err = std::abs(e.compressive_mean_n - target);
  if (err <= o.rel_tol * target) return true;
  const double se = e.seeds > 1 ? e.compressive_sd_n / std::sqrt(static_cast<double>(e.seeds)) : 0.0;
  return e.seeds >= o.noise_stop_min_seeds && err <= o.noise_stop * se;
}

void check_inputs(const std::vector<CalibrationTarget>& targets, const CompressionOptions& o) {
  if (!(std::isfinite(o.shear_modulus_min_pa) && std::isfinite(o.shear_modulus_max_pa) && o.shear_modulus_min_pa > 0 &&
        o.shear_modulus_min_pa <= o.shear_modulus_max_pa))
    throw std::invalid_argument("compression fit bounds: need 0 < bed-g-min <= bed-g-max (Pa, the soil's shear modulus)");
  if (o.max_evaluations_per_condition < 1) throw std::invalid_argument("compression fit: max evaluations must be >= 1");
  if (!(o.rel_tol >= 0 && o.noise_stop >= 0 && o.force_exponent > 0 && o.first_shear_modulus_pa > 0))
    throw std::invalid_argument("compression fit: tolerance and noise stop must be >= 0, the exponent and start > 0");
  for (const auto& t : targets)
    if (!(t.compressive_n > 0))
      throw std::invalid_argument("compression target " + t.texture + " " + std::to_string(t.water_content_pct) +
                                  " %: measured compressive force must be > 0");
}

// F ∝ G^p through one evaluated point: the G that gives the target.
double power_law_step(double g, double f, double target, double p) {
  return f > 0 ? g * std::pow(target / f, 1.0 / p) : 2.0 * g;
}

// One condition: x = G searched in [lo, hi] within one budget.
class OneCondition {
 public:
  using Progress = std::function<void(const CompressionFit&, const CompressionEvaluation&)>;
  OneCondition(const CalibrationTarget& t, const CompressionOptions& o, const EvaluateCompression& evaluate,
               const Progress& progress)
      : t_(t), o_(o), evaluate_(evaluate), progress_(progress) {
    fit_.target = t;
  }

  CompressionFit run(double x_start) {
    const double lo = o_.shear_modulus_min_pa, hi = o_.shear_modulus_max_pa, range = hi - lo;
    std::vector<Point> pts;
    double x = std::clamp(x_start, lo, hi);
    for (int budget = o_.max_evaluations_per_condition; budget > 0; --budget) {
      const CompressionEvaluation e = evaluate(x);
      pts.push_back({x, e.compressive_mean_n});
      if (close_enough(e, t_.compressive_n, o_)) return finish("tolerance");
      // First step: the power law; then the shared noisy step.
      double nx = pts.size() == 1 ? power_law_step(x, e.compressive_mean_n, t_.compressive_n, o_.force_exponent)
                                  : next_x(pts, t_.compressive_n, lo, hi, range, &already_tried);
      nx = std::clamp(nx, lo, hi);
      if (already_tried(pts, nx, range)) {
        const bool at_bound = nx >= hi * (1 - 1e-9) || nx <= lo * (1 + 1e-9);
        return finish(at_bound ? "G at bound" : "no progress (step repeats an evaluated point)");
      }
      x = nx;
    }
    return finish("budget");
  }

 private:
  CompressionEvaluation evaluate(double g) {
    CompressionEvaluation e = evaluate_(t_, g);
    e.shear_modulus_pa = g;
    fit_.history.push_back(e);
    if (progress_) progress_(fit_, e);
    return e;
  }

  CompressionFit finish(const char* why) {
    return detail::best_of_history(
        std::move(fit_), &CompressionEvaluation::compressive_mean_n, t_.compressive_n,
        [&](const CompressionEvaluation& e) { return close_enough(e, t_.compressive_n, o_); }, why);
  }

  const CalibrationTarget& t_;
  const CompressionOptions& o_;
  const EvaluateCompression& evaluate_;
  const Progress& progress_;
  CompressionFit fit_;
};

}  // namespace

std::vector<CompressionFit> compression_search(
    const std::vector<CalibrationTarget>& targets, const CompressionOptions& o, const EvaluateCompression& evaluate,
    const std::function<void(const CompressionFit&, const CompressionEvaluation&)>& progress) {
  check_inputs(targets, o);
  std::vector<CompressionFit> fits(targets.size());
  double g_prev = o.first_shear_modulus_pa, f_prev = -1;  // the previous answer (none yet: f_prev < 0)
  for (std::size_t i : search_order(targets)) {
    // Start from the previous condition's answer moved along the power law to this target
    // (the previous water content's bed is the nearest evidence).
    const double x_start =
        f_prev < 0 ? g_prev : power_law_step(g_prev, f_prev, targets[i].compressive_n, o.force_exponent);
    CompressionFit fit = OneCondition(targets[i], o, evaluate, progress).run(x_start);
    g_prev = fit.best.shear_modulus_pa;
    f_prev = fit.best.compressive_mean_n;
    fits[i] = std::move(fit);
  }
  return fits;
}

}  // namespace rig::calibration
