#pragma once
// The rate law's exponent β (rig::sim::RateParams, acting on the compressive resistance:
// F(v) = F_twin (ε̇/ε̇_ref)^β) from the compression measured at two or more penetration speeds,
// and its uncertainty from the seeds.
//
// Per condition the compression search finds G at the reference speed, where the seed-mean
// compressive peak F̄ of the twin matches the measured one. The twin's skeleton is rate-
// independent (sim/README.md "Rate law": 3 % between 50 and 500 mm/min on the same beds), so
// at a further speed v_k the law must give the factor F_k / F̄, and β is the least-squares
// slope through the origin of y_k = ln(F_k / F̄) on x_k = ln(v_k / v_ref) (the factor is 1
// at the reference by construction; exact with two speeds).
//
// Uncertainty: a bootstrap over the twin's beds (F̄ is a seed mean); the measured peaks are
// taken as they are (the tables give means). The standard error is the resamples' SD, the
// interval their 2.5 and 97.5 % quantiles. Pure: no twin here.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rig::calibration {

// One further speed's measured compressive peak at the condition.
struct MeasuredCompression {
  double speed_mm_min = 0;
  double measured_n = 0;
};

struct RateFit {
  double exponent = 0;                 // β, within [0, kMaxRateExponent]
  double raw_exponent = 0;             // the slope before the bounds
  double se = 0;                       // bootstrap SD of β
  double ci_low = 0, ci_high = 0;      // 95 % bootstrap percentile interval (bounded alike)
  std::size_t seeds = 0;               // beds behind F̄
  std::string note;                    // empty, or why β was bounded
};

// β's bounds: compression may not fall with speed, and must rise slower than it.
inline constexpr double kMaxRateExponent = 0.95;

// twin_peaks_n: the seeds' compressive peaks of the chosen point at the reference speed, in
// bed order. Throws std::invalid_argument without a further speed, with one at the reference
// speed, or with a non-positive speed, peak or seed mean.
RateFit fit_rate_exponent(double reference_speed_mm_min, std::span<const double> twin_peaks_n,
                          std::span<const MeasuredCompression> other_speeds, std::uint64_t bootstrap_seed = 20261224,
                          int resamples = 2000);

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
