#pragma once
// The compression search: per texture x water content, the soil's shear modulus G (the
// stiffness of the twin's aggregates, `soil.shear_modulus_pa`: every particle contact's E*
// and G*) such that the seed-mean compressive peak of the twin matches the measured one
// (Table 10). It runs before the adhesion search (calibration_search.hpp), which then fits
// Δγ and f0 with this G in the bed.
//
// Why the stiffness. The compressive force is the bed's resistance to the cone; with the
// elastic–plastic rolling spring (rig/sim/contact/rolling_resistance.hpp) the bed of 10 mm
// spheres resists quasi-statically, and its resistance rises with the particles' stiffness
// about as G^0.9 (sandy loam 15 %, 8 seeds at 500 mm/min: 29, 54, 75, 97, 232 N at G = 1, 2,
// 3, 5, 10 MPa), without a rate artefact (sim/README.md "Rate behaviour"). Moist soil is
// softer: the aggregates' modulus falls as water content rises past the plastic limit, the
// way Table 10's compression does. The earlier alternative, a bed cohesion (the soil
// contacts' own f0), made the cohesive bed grip the cone on the way out (1.6 N of pull-out
// force on sandy loam 10 % whatever the cone's f0; Table 10: 0.196 N).
//
// The search is the noisy 1-D root search of the adhesion search (least-squares steps,
// bisection, proportional expansion) on x = G; the first step of each condition follows the
// power law F ∝ G^p from the previous condition's answer (or from the starting G).
// No monotonicity in water content is imposed: compression peaks at 15 % (paper §3.1).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "rig/calibration/calibration_search.hpp"

namespace rig::calibration {

struct CompressionOptions {
  // G range, Pa. The twin's particles stand for soil aggregates; 0.3–30 MPa spans soft wet
  // to firm dry agricultural soil (Young's moduli of about 1–80 MPa), and bounds the cost:
  // the time step scales as 1/√G (20 % of the Rayleigh step, paper §2.6).
  double shear_modulus_min_pa = 3e5;
  double shear_modulus_max_pa = 3e7;
  double first_shear_modulus_pa = 3e6;  // the twin's default (sim/README.md "Defaults")
  // F ∝ G^p for the first step of a condition: p = 0.9 measured (see above).
  double force_exponent = 0.9;
  double rel_tol = 0.05;        // stop at 5 % relative error of the seed-mean compression ...
  double noise_stop = 1.0;      // ... or within this many standard errors of the seed mean
  std::size_t noise_stop_min_seeds = 5;
  int max_evaluations_per_condition = 5;
};

// One condition's seeds at one G (penetration replays).
struct CompressionEvaluation {
  double shear_modulus_pa = 0;
  double compressive_mean_n = 0;
  double compressive_sd_n = 0;
  std::size_t seeds = 0;
  std::vector<std::string> failures;
  double wall_s = 0;
  std::vector<double> compressive_n;  // per completed run, in bed order
};

using EvaluateCompression = std::function<CompressionEvaluation(const CalibrationTarget&, double shear_modulus_pa)>;

struct CompressionFit {
  CalibrationTarget target;
  CompressionEvaluation best;                  // smallest |error| of the history
  std::vector<CompressionEvaluation> history;  // in order
  double rel_error = 0;                        // (F̄_sim − F_exp) / F_exp at best
  bool converged = false;
  std::string note;                            // "tolerance", "G at bound", "budget", ...
};

// Throws std::invalid_argument for bad bounds or a target whose compressive_n <= 0.
// Conditions are searched per texture in increasing water content (each starts from the
// previous answer).
std::vector<CompressionFit> compression_search(
    const std::vector<CalibrationTarget>& targets, const CompressionOptions& o, const EvaluateCompression& evaluate,
    const std::function<void(const CompressionFit&, const CompressionEvaluation&)>& progress = {});

}  // namespace rig::calibration
