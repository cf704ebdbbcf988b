#pragma once
// The rate law's exponent β (rig::sim::RateParams: G_pen = G (ε̇/ε̇_ref)^β) from the
// compression fitted at two or more penetration speeds, and its uncertainty from the seeds.
//
// Per condition the compression search finds, at each speed v_k, the soil stiffness G_k whose
// seed-mean compressive peak matches the measured one there. The twin's skeleton is rate-
// independent (sim/README.md "Rate law"), so G_k is the stiffness the law must give at v_k,
// and β is the slope of ln G_k against ln v_k (least squares; exact with two speeds).
//
// Uncertainty: a bootstrap over the seeds. The speeds' runs share their beds (seed s at every
// speed is one bed), so the resample draws bed indices once for all speeds. A resample's mean
// F̄*_k moves G_k along the twin's power law F ∝ G^p (compression_search.hpp, p = 0.9):
// ln G*_k = ln G_k − (ln F̄*_k − ln F̄_k) / p, which gives one β*; the standard error is their
// SD, the interval their 2.5 and 97.5 % quantiles. Pure: no twin here.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rig::calibration {

// One speed's compression fit at one condition.
struct SpeedCompression {
  double speed_mm_min = 0;
  double shear_modulus_pa = 0;         // G_k fitted there
  std::vector<double> compressive_n;   // the seeds' peaks at G_k, in bed order (all speeds alike)
  double measured_n = 0;               // the measured compressive peak at that speed
};

struct RateFit {
  double exponent = 0;                 // β, within [0, kMaxRateExponent]
  double raw_exponent = 0;             // the slope before the bounds
  double se = 0;                       // bootstrap SD of β
  double ci_low = 0, ci_high = 0;      // 95 % bootstrap percentile interval (bounded alike)
  std::size_t seeds = 0;               // beds behind it (common to every speed)
  std::string note;                    // empty, or why β was bounded
};

// β's bounds: compression may not fall with speed, and must rise slower than it.
inline constexpr double kMaxRateExponent = 0.95;

// Throws std::invalid_argument with fewer than two distinct speeds, a non-positive G or mean,
// or a speed without peaks. Seed lists of different lengths (a run failed at one speed) are
// resampled speed by speed, unpaired, and the note says so. force_exponent is p above.
RateFit fit_rate_exponent(std::span<const SpeedCompression> speeds, double force_exponent,
                          std::uint64_t bootstrap_seed = 20261224, int resamples = 2000);

// The conditions of one texture pooled as a random-effects mean (DerSimonian–Laird): the
// conditions' β differ by more than their seeds' noise (the soils differ with water content),
// so the pooled SE includes the between-condition variance τ² and between_sd is τ. A β with
// no spread gets the smallest SE of the others. 95 % normal interval, bounded like β.
struct PooledRate {
  double exponent = 0, se = 0, ci_low = 0, ci_high = 0;
  double between_sd = 0;
  std::size_t conditions = 0;
};
PooledRate pool_rate_exponents(std::span<const RateFit> fits);

}  // namespace rig::calibration
