#pragma once
// The bed-cohesion search: per texture x water content, the soil's own pull-off force
// f0_pp (the EEPA constant pull-off force of particle–particle contacts, paper §2.4 eq. 1)
// such that the seed-mean compressive peak of the twin matches the measured one (Table 10).
// It runs before the adhesion search (calibration_search.hpp), which then fits the
// particle–tool Δγ and f0 with this f0_pp in the bed.
//
// Why a separate parameter. The compressive force is the bed's resistance to the cone, the
// adhesive force the cone–soil bond: two mechanisms (the paper's Discussion: inter-particle
// bonding and capillary cohesion govern compression, the soil–metal f0 the adhesion; its
// Tables 12/13 let Δγ carry compression and f0 adhesion). In this twin the bed of 10 mm spheres under gravity alone resists with
// 5–10 N (sandy loam 15 %, G = 1e7 Pa) against the measured 77 N; a stiffer particle raises
// the force at 500 mm/min only through contact damping and collisions (at G = 1e9 Pa it
// falls to 8 N at 50 mm/min, a numerical rate effect), while cohesion raises the quasi-static
// strength: the moist soil's capillary bonding between aggregates, which rises and falls
// with water content as Table 10's compression does. Δγ_pp within the paper's 0.1–1 J/m²
// cannot carry it here: (3/2)πΔγa is below 0.05 N at these contact radii. The search is the noisy 1-D root search
// of the adhesion search (least-squares steps, bisection, proportional expansion) on x = |f0_pp|,
// starting from an affine model F ≈ F(x0) + s (x − x0) whose slope is carried over from the
// previous condition. No monotonicity in water content is imposed: compression peaks at
// 15 % (paper §3.1).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "rig/calibration/calibration_search.hpp"

namespace rig::calibration {

struct CohesionOptions {
  // f0_pp range, N (f0 < 0). The twin's 10 mm particles stand for soil aggregates; a bond
  // of F newtons between them gives a bed tensile strength of about φ k F / (π d²) (Rumpf
  // 1962; φ ≈ 0.57, k ≈ 6 contacts): 1 N ≈ 11 kPa. −20 N (≈ 220 kPa) is above any moist
  // agricultural soil's tensile strength and bounds the search.
  double bed_pull_off_min_n = -20.0;
  double bed_pull_off_max_n = -0.01;
  double rel_tol = 0.05;        // stop at 5 % relative error of the seed-mean compression ...
  double noise_stop = 1.0;      // ... or within this many standard errors of the seed mean
  std::size_t noise_stop_min_seeds = 5;
  int max_evaluations_per_condition = 5;
  // First step's slope, N of compression per N of |f0_pp|: measured on sandy loam 15 % at
  // 500 mm/min, 2 seeds each, 7.6/9.8 N at −0.01 N, 23.1/12.3 N at −3 N, 54.7/55.5 N at −10 N
  // (about 4.6 N/N). Later conditions carry the slope of the previous fit.
  double initial_compression_per_pull_off = 4.6;
  double first_pull_off_n = -10.0;  // where the first condition starts
};

// One condition's seeds at one f0_pp (penetration replays).
struct CompressionEvaluation {
  double bed_pull_off_force_n = 0;
  double compressive_mean_n = 0;
  double compressive_sd_n = 0;
  std::size_t seeds = 0;
  std::vector<std::string> failures;
  double wall_s = 0;
};

using EvaluateCompression = std::function<CompressionEvaluation(const CalibrationTarget&, double bed_pull_off_force_n)>;

struct CohesionFit {
  CalibrationTarget target;
  CompressionEvaluation best;                  // smallest |error| of the history
  std::vector<CompressionEvaluation> history;  // in order
  double rel_error = 0;                        // (F̄_sim − F_exp) / F_exp at best
  bool converged = false;
  std::string note;                            // "tolerance", "f0_pp at bound", "budget", ...
};

// Throws std::invalid_argument for bad bounds or a target whose compressive_n <= 0.
// Conditions are searched per texture in increasing water content (the slope carries over).
std::vector<CohesionFit> cohesion_search(
    const std::vector<CalibrationTarget>& targets, const CohesionOptions& o, const EvaluateCompression& evaluate,
    const std::function<void(const CohesionFit&, const CompressionEvaluation&)>& progress = {});

}  // namespace rig::calibration
