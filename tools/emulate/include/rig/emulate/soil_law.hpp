#pragma once
// The emulator's soil response law: the axial force on the cone as a function of where
// the stand's crosshead has been. Pure functions plus a small history object; the
// emulator (tools/emulate/app) evaluates it at every A/D sample of the indicator.
//
// Coordinates. Stand travel is positive up, negative down (Mark-10 convention, ESM303
// PC-control command set). The soil surface is at travel `surface_mm` measured from the
// stand's power-on zero (the `z` command moves the displayed zero, not the soil). Depth
// z = surface_mm - travel_mm; z > 0 means the tip is in the soil. Compression is
// positive (what the indicator displays when the cone is pushed), tension negative.
//
// The shape is the paper's Fig. 9 (force-displacement of the cone test, §3.1): the force
// rises with depth to the compressive peak at full depth, drops quickly on reversal, then
// a tensile adhesion peak shortly after the pull-out starts decays to zero as the cone
// leaves the soil. The law, with z_max the running maximum depth of the current
// penetration and v the penetration speed at which z_max was reached (while loading, the
// crosshead's speed):
//   z <= 0 (tip above the surface)          F = 0; z_max is reset to 0, so the next
//                                           penetration starts fresh (a new specimen).
//   z >= z_max (loading)                    F = Fc(z, v) = compressive_n_at_ref * r(v) * (z / ref_depth_mm)^exponent
//                                           r(v) = (v / 500 mm/min)^rate_exponent
//   u = z_max - z upward travel since the deepest point, ue = min(unload_mm, z_max):
//   0 <= u <= ue (elastic unloading)        F = Fc(z_max, v) * (1 - u / ue)
//   ue < u (adhesion)                       F = -A(v) * min(1, (u - ue) / adhesion_rise_mm,
//                                                           z / max(z_peak, adhesion_rise_mm))
//                                           A(v) = adhesive_n * max(0, 1 + adhesion_rate_per_decade
//                                                                      * log10(v / 500 mm/min))
//                                           with z_peak = z_max - ue - adhesion_rise_mm, the
//                                           depth at which the tension peaks: it rises
//                                           linearly over adhesion_rise_mm, then decays
//                                           linearly to 0 as the tip comes back to the surface.
// Moving down again before leaving the soil retraces the same curve (elastic reload) and
// rejoins the loading law once z passes z_max. The force is continuous in travel at one
// speed; a change of speed while loading steps it by the rate term r(v). The adhesion
// depends on the penetration speed v too (the paper varies the penetration speed and keeps
// the extraction at 5 mm/min, §2.3), not on the extraction speed.
//
// Rate terms. The paper measured every condition at 500 mm/min (Table 10) and 50 mm/min
// (Table 11). With a specimen (soil_specimen.hpp) the law goes through both tables: rate_exponent
// b = ln(F_500 / F_50) / ln 10 per condition (0.08-0.42), so r(50) = F_50 / F_500 exactly,
// and adhesion_rate_per_decade = (A_500 - A_50) / A_500, so A(50) = A_50 exactly. Between
// the two speeds and outside them (the stand runs 0.5-1100 mm/min) the same power law and
// the same line in log speed hold: an extrapolation, not a measurement. (The paper's
// Discussion speaks of a "three-fold" compressive increase; its tables give 1.2-2.6,
// common/reference/README.md.) Without a specimen both are 0: no dependence on the speed.
//
// Peaks of one full penetration-extraction cycle to depth z_max: the compressive peak is
// exactly Fc(z_max, v) and, whenever z_max >= unload_mm + 2 * adhesion_rise_mm (2.3 mm with
// the defaults), the adhesive peak is exactly -A(v), reached at depth z_peak. For
// shallower cycles the adhesive peak is smaller: A(v) * (z_max - ue) / (2 * rise).

#include <cstdint>

#include "rig/emulate/soil_replicate.hpp"

namespace rig::emulate {

struct SoilLawParams {
  // Stand travel at which the tip touches the soil. Default -10 mm: after zeroing the
  // stand with the cone clear of the soil, the tip touches it 10 mm lower.
  double surface_mm = -10.0;
  // Loading law Fc(z) = compressive_n_at_ref * (z / ref_depth_mm)^exponent. Defaults:
  // 60 N at 30 mm (the paper's 30 mm penetration depth, §2.3) - inside the 34-77 N range
  // of compressive forces in the paper's Table 10 - and an exponent of 1.2 (resistance
  // growing slightly faster than linearly with depth, as a cone's contact area does).
  // compressive_n_at_ref is the force at 500 mm/min (kRateRefSpeed_mm_min), the speed of
  // the paper's Table 10; a specimen (soil_specimen.hpp) sets it from that table.
  double compressive_n_at_ref = 60.0;
  double ref_depth_mm = 30.0;
  double exponent = 1.2;
  // r(v) = (v / 500 mm/min)^rate_exponent. 0 (no rate dependence) keeps the law of a run
  // without a specimen as it always was; with a specimen the configuration defaults it to
  // the specimen's b = ln(F_500 / F_50) / ln 10 (specimen_rate_exponent, Tables 10 and 11).
  double rate_exponent = 0.0;
  static constexpr double kRateRefSpeed_mm_min = 500.0;
  // Elastic unloading: upward travel over which the compressive force falls to zero.
  double unload_mm = 0.3;
  // Adhesive pull-off: the peak tension at 500 mm/min penetration (positive number;
  // displayed as -adhesive_n). Default 1.5 N, inside the 0.1-2.2 N range of the paper's
  // Table 10.
  double adhesive_n = 1.5;
  // A(v) = adhesive_n * max(0, 1 + adhesion_rate_per_decade * log10(v / 500 mm/min)): the
  // adhesion's change per decade of penetration speed, a fraction of adhesive_n, in
  // [-1, 1]. 0 (the default without a specimen): speed-independent; with a specimen the
  // configuration defaults it to specimen_adhesion_rate_per_decade (Tables 10 and 11).
  double adhesion_rate_per_decade = 0.0;
  // Upward travel (after the elastic unloading) over which the tension builds to its peak.
  double adhesion_rise_mm = 1.0;
  // Replicate scatter (soil_replicate.hpp): SD, % of the peak, of each penetration's
  // factors on compressive_n_at_ref and adhesive_n. 0 (the default without a specimen):
  // every penetration gives the same peaks, as the law always did.
  double replicate_sd_pct = 0.0;

  // Throws std::invalid_argument naming the offending parameter (its CLI/TOML key).
  void validate() const;
};

// r(v) = (v / 500 mm/min)^rate_exponent; exactly 1 when rate_exponent is 0.
// Precondition: penetration_speed_mm_min > 0 (the stand's range is 0.5-1100 mm/min).
double rate_factor(const SoilLawParams& p, double penetration_speed_mm_min);

// Fc(z, v): the loading law; 0 for z <= 0.
double loading_force_n(const SoilLawParams& p, double depth_mm, double penetration_speed_mm_min);

// depth z for a stand travel.
inline double depth_mm(const SoilLawParams& p, double travel_mm) { return p.surface_mm - travel_mm; }

// The law above as a pure function of (running maximum depth, current depth, speed at
// which the maximum depth was reached). Precondition: max_depth_mm >= depth_mm (the
// caller keeps the running maximum).
double soil_force_n(const SoilLawParams& p, double max_depth_mm, double depth_mm, double penetration_speed_mm_min);

// A(v): the adhesion of a penetration at penetration_speed_mm_min (a magnitude, >= 0);
// exactly adhesive_n when adhesion_rate_per_decade is 0. Precondition: speed > 0.
double adhesive_force_at_speed_n(const SoilLawParams& p, double penetration_speed_mm_min);

// Depth at which the adhesive peak of a cycle to max_depth_mm is reached (independent of
// the speeds), and its value (negative) after a penetration at penetration_speed_mm_min.
// Used by tests and by `status`.
double adhesive_peak_depth_mm(const SoilLawParams& p, double max_depth_mm);
double adhesive_peak_force_n(const SoilLawParams& p, double max_depth_mm, double penetration_speed_mm_min);

// The history the law needs: the running maximum depth and the speed it was reached at.
// Feed it the travel at every point where the motion may change (each command that changes
// the direction or the speed, each limit stop) and at every sample; between those points
// travel is monotone at one speed, so the maximum over a segment is at one of its ends and
// the state is exact.
//
// Each penetration (the tip coming from above the surface) is one replicate: it draws its
// factors replicate_factors(seed, index, replicate_sd_pct), index 0, 1, 2, ... counting
// the penetrations since construction, and the law of that penetration is cycle_params().
class SoilContact {
 public:
  explicit SoilContact(const SoilLawParams& params, std::uint64_t seed = 1);
  // Updates the history with the crosshead at travel_mm, having moved there at
  // speed_mm_min (the segment since the previous update), and returns the force there.
  double update(double travel_mm, double speed_mm_min);
  double max_depth_mm() const { return max_depth_mm_; }
  // Speed at which max_depth_mm was reached (500 mm/min before any penetration).
  double penetration_speed_mm_min() const { return penetration_speed_mm_min_; }
  const SoilLawParams& params() const { return params_; }
  // The law of the current (or, out of the soil, the last) penetration: params() with its
  // replicate factors applied to compressive_n_at_ref and adhesive_n.
  SoilLawParams cycle_params() const;
  // Penetrations begun so far (the current one is penetrations() - 1) and its factors.
  std::uint64_t penetrations() const { return penetrations_; }
  const ReplicateFactors& replicate() const { return factors_; }
  // New parameters (control command `set`); the history and the factors are kept.
  void set_params(const SoilLawParams& params);

 private:
  SoilLawParams params_;
  std::uint64_t seed_;
  std::uint64_t penetrations_ = 0;
  ReplicateFactors factors_;
  double max_depth_mm_ = 0.0;
  double penetration_speed_mm_min_ = SoilLawParams::kRateRefSpeed_mm_min;
};

}  // namespace rig::emulate
