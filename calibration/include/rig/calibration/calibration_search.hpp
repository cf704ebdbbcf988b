#pragma once
// The calibration search (paper §3.2.2, eq. 6), independent of the twin:
// it sees the DEM only through an `Evaluate` callback that runs the seeds of one
// condition at (Δγ, f0) and returns the seed-mean adhesion. Tested on cheap synthetic
// objectives (tests/calibration/unit/calibration_search_test.cpp).
//
// Objective (eq. 6): Σ_s Σ_w [(Ā_sim(s,w; Δγ, f0) − A_exp(s,w)) / A_exp(s,w)]², subject to
// Δγ(s,10) ≤ Δγ(s,15) ≤ Δγ(s,20) ≤ Δγ(s,25) and the bounds. The sum separates by
// condition once Δγ's order is respected, and with f0 free each term can be driven to ~0
// along a whole curve of (Δγ, f0): eq. 6 alone does not pin Δγ. We therefore follow the
// paper's division of labour (§2.7, §3.2.1: "Δγ adjusted to reproduce moisture-dependent
// trends and f0 tuned to match the absolute magnitude"):
//  1. Δγ(s,w) starts on a trend: the isotonic (pool-adjacent-violators) regression of the
//     texture's measured adhesion on w, scaled linearly into [Δγ_min, Δγ_max] by the
//     largest measured adhesion of all textures — monotone by construction;
//  2. per condition, in increasing w, f0 is found by a noise-aware 1-D root search on the
//     seed-mean adhesion (below); if f0 reaches a bound before the target, Δγ is searched
//     the same way with f0 at that bound, never below the Δγ already used at a lower w
//     of the same texture (so monotonicity holds whatever happens) nor outside its bounds.
//
// Noise: seeds make Ā_sim noisy. The search (a) evaluates every point on the same settled
// beds (common random numbers: the caller reuses one bed per seed), so differences between
// evaluations are differences of parameters, not of packings; (b) steps by a least-squares
// line through the evaluations nearest the target (regression, not a two-point secant that
// amplifies noise), starting from a proportional model Ā ∝ |f0| whose slope is carried
// over from the previous condition (first guesses land close: usually 2–3 evaluations);
// (c) stops when the error is below max(rel_tol × target, abs_tol_n) or below noise_stop ×
// the standard error of the seed mean (what the seeds can resolve), or when the step
// repeats an evaluated point, or at the budget. The answer is always an evaluated point (never a
// surrogate prediction), so the stored simulated values are real runs.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rig::calibration {

struct CalibrationTarget {
  std::string texture;
  double water_content_pct = 0;
  double adhesive_n = 0;     // A_exp, > 0
  double compressive_n = 0;  // measured, for the report only (not fitted, paper §2.7)
  // The compression fit at a further speed (the rate law): the speed whose series gave
  // compressive_n; 0 at the calibration's reference speed.
  double speed_mm_min = 0;
};

struct SearchBounds {
  double surface_energy_min_j_m2 = 0.1;  // paper §3.2.2: Δγ = 0.1–1.0 J/m²
  double surface_energy_max_j_m2 = 1.0;
  double pull_off_min_n = -0.15;          // paper §3.2.2: f0 = −0.01 to −0.15 N (f0 < 0)
  double pull_off_max_n = -0.01;
};

struct SearchOptions {
  SearchBounds bounds;
  double rel_tol = 0.02;         // stop at 2 % relative error of the seed-mean adhesion
  // ... or at this absolute error, N: the 0.1 N conditions of Table 10 would otherwise chase
  // 0.002 N, a hundredth of the CI-600A's 0.02 kgf (0.196 N) display step they were read with.
  double abs_tol_n = 0.01;
  // ... or below this many standard errors of the seed mean (what the seeds can resolve:
  // a smaller error is not distinguishable from zero), when the evaluation has at least
  // noise_stop_min_seeds seeds (an SD of fewer is too rough an estimate: with 2 seeds it
  // has one degree of freedom).
  double noise_stop = 1.0;
  std::size_t noise_stop_min_seeds = 5;
  int max_evaluations_per_condition = 6;
  // First |f0| of the first condition = A_exp / this slope (adhesion per newton of |f0|);
  // 0: the middle of the |f0| range. Later conditions carry the slope learnt on the previous.
  double initial_adhesion_per_pull_off = 0;
};

// What an evaluator that also fits compression found inside one evaluation: the bed
// stiffness at which the evaluation ran (compression_search.hpp; calibrate.cpp).
struct StiffnessAtEvaluation {
  double shear_modulus_pa = 0;
  double rel_error = 0;   // (F̄_sim − F_exp) / F_exp of the compressive peak there
  bool converged = false;
  int evaluations = 0;    // penetration replays of that inner search
  std::string note;
  std::vector<double> compressive_n;  // the seeds' peaks at shear_modulus_pa, in bed order
};

// The result of running the seeds of one condition at one parameter point.
struct Evaluation {
  double surface_energy_j_m2 = 0;
  double pull_off_force_n = 0;
  double adhesive_mean_n = 0;
  double adhesive_sd_n = 0;
  double compressive_mean_n = 0;
  double compressive_sd_n = 0;
  std::size_t seeds = 0;             // completed runs behind the means
  std::vector<std::string> failures; // why runs failed (they are left out of the means)
  double wall_s = 0;
  std::vector<long long> run_ids;  // the simulation runs behind it, as the Evaluate numbers them (if any)
  std::optional<StiffnessAtEvaluation> stiffness;  // set by an evaluator that fits compression
};

using Evaluate = std::function<Evaluation(const CalibrationTarget&, double surface_energy_j_m2,
                                          double pull_off_force_n)>;

struct ConditionFit {
  CalibrationTarget target;
  Evaluation best;                  // the evaluation chosen (smallest |error|)
  std::vector<Evaluation> history;  // every evaluation, in order
  double rel_error = 0;             // (Ā_sim − A_exp) / A_exp at best
  bool converged = false;
  std::string note;                 // why it stopped ("tolerance", "bound f0", ...)
};

struct SearchResult {
  std::vector<ConditionFit> fits;  // in the order of the targets
  std::size_t evaluations = 0;
  std::size_t simulations = 0;     // Σ seeds over evaluations
  double objective = 0;            // eq. 6 at the chosen points
};

// Δγ trend of step 1 for every target (same order).
std::vector<double> surface_energy_trend(const std::vector<CalibrationTarget>& targets, const SearchBounds& b);

// The order both searches visit the conditions in: per texture, increasing water content
// (Δγ's monotonicity is enforced forward; the compression search starts from the previous answer).
std::vector<std::size_t> search_order(const std::vector<CalibrationTarget>& targets);

// Isotonic (non-decreasing) least-squares regression of y in the given order (PAVA).
std::vector<double> isotonic_non_decreasing(const std::vector<double>& y);

// Throws std::invalid_argument for bad bounds (min > max, f0 > 0, Δγ < 0) or a target
// with A_exp <= 0. `progress` (optional) is called after every evaluation.
SearchResult calibrate_search(const std::vector<CalibrationTarget>& targets, const SearchOptions& o,
                              const Evaluate& evaluate,
                              const std::function<void(const ConditionFit&, const Evaluation&)>& progress = {});

}  // namespace rig::calibration
