#include "rig/calibration/calibration_search.hpp"

#include "rig/common/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "noisy_root.hpp"

namespace rig::calibration {
namespace {

using detail::already_tried;
using detail::next_x;
using detail::Point;

// The seed mean's SE, as every twin figure states it (common::standard_error).
double standard_error(const Evaluation& e) {
  return common::standard_error(common::Summary{e.seeds, e.adhesive_mean_n, e.adhesive_sd_n, 0, 0, 0});
}

bool close_enough(const Evaluation& e, double target, const SearchOptions& o) {
  const double err = std::abs(e.adhesive_mean_n - target);
  if (err <= std::max(o.rel_tol * target, o.abs_tol_n)) return true;
  return e.seeds >= o.noise_stop_min_seeds && err <= o.noise_stop * standard_error(e);
}

}  // namespace

std::vector<double> isotonic_non_decreasing(const std::vector<double>& y) {
  // Pool adjacent violators: blocks of (mean, weight), merged while a block's mean is
  // below its left neighbour's.
  struct Block {
    double mean;
    double weight;
    std::size_t count;
  };
  std::vector<Block> blocks;
  for (double v : y) {
    blocks.push_back({v, 1.0, 1});
    while (blocks.size() > 1 && blocks[blocks.size() - 2].mean > blocks.back().mean) {
      Block b = blocks.back();
      blocks.pop_back();
      Block& a = blocks.back();
      a.mean = (a.mean * a.weight + b.mean * b.weight) / (a.weight + b.weight);
      a.weight += b.weight;
      a.count += b.count;
    }
  }
  std::vector<double> out;
  for (const auto& b : blocks) out.insert(out.end(), b.count, b.mean);
  return out;
}

std::vector<double> surface_energy_trend(const std::vector<CalibrationTarget>& targets, const SearchBounds& b) {
  double a_max = 0;
  for (const auto& t : targets) a_max = std::max(a_max, t.adhesive_n);
  std::vector<double> out(targets.size(), b.surface_energy_min_j_m2);
  if (a_max <= 0) return out;
  std::map<std::string, std::vector<std::size_t>> by_texture;
  for (std::size_t i = 0; i < targets.size(); ++i) by_texture[targets[i].texture].push_back(i);
  for (auto& [tex, idx] : by_texture) {
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t l, std::size_t r) { return targets[l].water_content_pct < targets[r].water_content_pct; });
    std::vector<double> y;
    for (auto i : idx) y.push_back(targets[i].adhesive_n);
    const auto iso = isotonic_non_decreasing(y);
    for (std::size_t k = 0; k < idx.size(); ++k)
      out[idx[k]] = b.surface_energy_min_j_m2 +
                    (b.surface_energy_max_j_m2 - b.surface_energy_min_j_m2) * std::clamp(iso[k] / a_max, 0.0, 1.0);
  }
  return out;
}

namespace {

void check_search_inputs(const std::vector<CalibrationTarget>& targets, const SearchOptions& o) {
  const auto& b = o.bounds;
  if (!(b.surface_energy_min_j_m2 >= 0 && b.surface_energy_min_j_m2 <= b.surface_energy_max_j_m2))
    throw std::invalid_argument("calibration bounds: need 0 <= dgamma-min <= dgamma-max (J/m^2)");
  if (!(b.pull_off_min_n <= b.pull_off_max_n && b.pull_off_max_n < 0))
    throw std::invalid_argument("calibration bounds: need f0-min <= f0-max < 0 (N; f0 is a tensile pull-off force)");
  if (o.max_evaluations_per_condition < 1) throw std::invalid_argument("calibration: max evaluations must be >= 1");
  if (!(o.rel_tol >= 0 && o.abs_tol_n >= 0 && o.noise_stop >= 0 && o.initial_adhesion_per_pull_off >= 0))
    throw std::invalid_argument("calibration: tolerances, noise stop and initial slope must be >= 0");
  for (const auto& t : targets)
    if (!(t.adhesive_n > 0))
      throw std::invalid_argument("calibration target " + t.texture + " " + std::to_string(t.water_content_pct) +
                                  " %: measured adhesion must be > 0");
}

double smallest_x_adhesion(const std::vector<Point>& pts) {
  return std::min_element(pts.begin(), pts.end(), [](auto& l, auto& r) { return l.x < r.x; })->a;
}
double largest_x_adhesion(const std::vector<Point>& pts) {
  return std::max_element(pts.begin(), pts.end(), [](auto& l, auto& r) { return l.x < r.x; })->a;
}

// One condition's search: phase 1 searches |f0| at the trend's Δγ; if f0 ends at a bound,
// phase 2 pins it there and searches Δγ within [floor, max]. Every evaluation counts
// against one budget and is kept in fit.history.
class ConditionSearch {
 public:
  using Progress = std::function<void(const ConditionFit&, const Evaluation&)>;
  ConditionSearch(const CalibrationTarget& t, const SearchOptions& o, const Evaluate& evaluate,
                  const Progress& progress, SearchResult& result)
      : t_(t), o_(o), evaluate_(evaluate), progress_(progress), result_(result),
        budget_(o.max_evaluations_per_condition) {
    fit_.target = t;
  }

  ConditionFit run(double dg, double floor, double slope_carry) {
    const auto& b = o_.bounds;
    const int bound_side = search_pull_off(dg, slope_carry);
    if (bound_side != 0 && budget_ > 0) {
      const double f0 = bound_side > 0 ? b.pull_off_min_n : b.pull_off_max_n;
      if ((bound_side > 0 && dg >= b.surface_energy_max_j_m2) || (bound_side < 0 && dg <= floor))
        reason_ = "f0 and surface energy at bounds";
      else
        search_surface_energy(dg, floor, f0, bound_side);
    }
    return finish();
  }

 private:
  Evaluation evaluate(double dgamma, double f0) {
    Evaluation e = evaluate_(t_, dgamma, f0);
    e.surface_energy_j_m2 = dgamma;
    e.pull_off_force_n = f0;
    fit_.history.push_back(e);
    ++result_.evaluations;
    result_.simulations += e.seeds;
    --budget_;
    if (progress_) progress_(fit_, e);
    return e;
  }

  // Phase 1: |f0| at fixed Δγ. Returns +1 if the target needs more adhesion than the
  // largest |f0| gives, -1 if less than the smallest gives, 0 otherwise.
  int search_pull_off(double dg, double slope_carry) {
    const auto& b = o_.bounds;
    const double x_lo = -b.pull_off_max_n, x_hi = -b.pull_off_min_n;  // |f0| range
    std::vector<Point> pts;
    double x = slope_carry > 0 ? t_.adhesive_n / slope_carry : 0.5 * (x_lo + x_hi);
    x = std::clamp(x, x_lo, x_hi);
    int bound_side = 0;
    while (budget_ > 0) {
      const Evaluation e = evaluate(dg, -x);
      pts.push_back({x, e.adhesive_mean_n});
      if (close_enough(e, t_.adhesive_n, o_)) {
        reason_ = "tolerance";
        break;
      }
      // First step: the proportional model through 0 (adhesion ~ |f0|); then next_x.
      double nx = pts.size() == 1 ? (e.adhesive_mean_n > 0 ? x * t_.adhesive_n / e.adhesive_mean_n : 2 * x)
                                  : next_x(pts, t_.adhesive_n, x_lo, x_hi, x_hi - x_lo, &already_tried);
      nx = std::clamp(nx, x_lo, x_hi);
      if (already_tried(pts, nx, x_hi - x_lo)) {
        if (nx >= x_hi * (1 - 1e-9) && largest_x_adhesion(pts) < t_.adhesive_n) bound_side = +1;
        else if (nx <= x_lo * (1 + 1e-9) && smallest_x_adhesion(pts) > t_.adhesive_n) bound_side = -1;
        reason_ = bound_side ? "f0 at bound" : "no progress (step repeats an evaluated point)";
        break;
      }
      x = nx;
    }
    if (reason_.empty()) reason_ = "budget";
    return bound_side;
  }

  // Phase 2: f0 pinned at the bound phase 1 reached, Δγ searched within [floor, max].
  void search_surface_energy(double dg, double floor, double f0, int bound_side) {
    const double lo = floor, hi = o_.bounds.surface_energy_max_j_m2;
    std::vector<Point> gp;
    for (const auto& e : fit_.history)
      if (e.pull_off_force_n == f0) gp.push_back({e.surface_energy_j_m2, e.adhesive_mean_n});
    double g = bound_side > 0 ? dg + 0.5 * (hi - dg) : lo + 0.5 * (dg - lo);
    reason_.clear();
    while (budget_ > 0) {
      const Evaluation e = evaluate(g, f0);
      gp.push_back({g, e.adhesive_mean_n});
      if (close_enough(e, t_.adhesive_n, o_)) {
        reason_ = "tolerance (surface energy moved, f0 at bound)";
        break;
      }
      double ng;
      if (gp.size() == 1) {
        // No slope yet: halve the remaining interval in the needed direction.
        const auto& p = gp.front();
        ng = p.a < t_.adhesive_n ? p.x + 0.5 * (hi - p.x) : lo + 0.5 * (p.x - lo);
      } else {
        ng = next_x(gp, t_.adhesive_n, lo, hi, hi - lo, &already_tried);
      }
      ng = std::clamp(ng, lo, hi);
      if (already_tried(gp, ng, hi - lo)) {
        reason_ = "f0 and surface energy at bounds";
        break;
      }
      g = ng;
    }
    if (reason_.empty()) reason_ = "budget";
  }

  // The answer: the evaluated point with the smallest error.
  ConditionFit finish() {
    return detail::best_of_history(
        std::move(fit_), &Evaluation::adhesive_mean_n, t_.adhesive_n,
        [&](const Evaluation& e) { return close_enough(e, t_.adhesive_n, o_); }, reason_);
  }

  const CalibrationTarget& t_;
  const SearchOptions& o_;
  const Evaluate& evaluate_;
  const Progress& progress_;
  SearchResult& result_;
  int budget_;
  ConditionFit fit_;
  std::string reason_;
};

}  // namespace

std::vector<std::size_t> search_order(const std::vector<CalibrationTarget>& targets) {
  std::vector<std::size_t> order(targets.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) {
    if (targets[l].texture != targets[r].texture) return targets[l].texture < targets[r].texture;
    return targets[l].water_content_pct < targets[r].water_content_pct;
  });
  return order;
}

SearchResult calibrate_search(const std::vector<CalibrationTarget>& targets, const SearchOptions& o,
                              const Evaluate& evaluate,
                              const std::function<void(const ConditionFit&, const Evaluation&)>& progress) {
  check_search_inputs(targets, o);
  const auto& b = o.bounds;
  const auto trend = surface_energy_trend(targets, b);
  SearchResult result;
  result.fits.resize(targets.size());
  double slope_carry = o.initial_adhesion_per_pull_off;  // adhesion per |f0| (N/N), then learnt
  std::map<std::string, double> dg_floor;
  for (std::size_t i : search_order(targets)) {
    const auto& t = targets[i];
    const double floor = std::max(b.surface_energy_min_j_m2,
                                  dg_floor.count(t.texture) ? dg_floor[t.texture] : b.surface_energy_min_j_m2);
    const double dg = std::clamp(trend[i], floor, b.surface_energy_max_j_m2);
    ConditionFit fit = ConditionSearch(t, o, evaluate, progress, result).run(dg, floor, slope_carry);
    dg_floor[t.texture] = fit.best.surface_energy_j_m2;
    if (fit.best.adhesive_mean_n > 0 && fit.best.pull_off_force_n < 0)
      slope_carry = fit.best.adhesive_mean_n / -fit.best.pull_off_force_n;
    result.objective += fit.rel_error * fit.rel_error;
    result.fits[i] = std::move(fit);
  }
  return result;
}

}  // namespace rig::calibration
