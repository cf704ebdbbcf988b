#pragma once
// A calibration of the twin's Δγ and f0 (paper §3.2.2, eq. 6) and, when it fits compression
// too, of the bed's stiffness G (compression_search.hpp), as stored in the immutable
// `calibrations` record (rig::db): per-condition values and fit errors, the per-texture
// mapping Δγ(w), f0(w), G(w) used to replay any trial, and how it was obtained.
#include <optional>
#include <string>
#include <vector>

#include "rig/common/fit_metrics.hpp"
#include "rig/common/regression.hpp"
#include "rig/calibration/apply_to.hpp"
#include "rig/sim/params.hpp"

namespace rig::calibration {

struct CalibratedCondition {
  std::string texture;
  double water_content_pct = 0;
  std::string source;                  // "paper Table 10", "trials 12,13,...", ...
  double surface_energy_j_m2 = 0;      // Δγ, particle–tool
  double pull_off_force_n = 0;         // f0, particle–tool (< 0)
  // The soil's shear modulus (every particle contact) fitted to the compressive peak
  // (compression_search.hpp); absent in calibrations that fit adhesion only.
  std::optional<double> bed_shear_modulus_pa;
  // f0 of the soil's own contacts (< 0): only in calibrations made with the earlier
  // bed-cohesion fit of the compressive peak; still applied when replaying them.
  std::optional<double> bed_pull_off_force_n;
  double compressive_rel_error = 0;    // (F̄_sim − F_exp) / F_exp of the compression fit
  bool compressive_converged = false;
  int compression_evaluations = 0;
  std::string compression_note;
  double adhesive_exp_n = 0, compressive_exp_n = 0;
  double adhesive_sim_mean_n = 0, adhesive_sim_sd_n = 0;
  double compressive_sim_mean_n = 0, compressive_sim_sd_n = 0;
  std::size_t seeds = 0;
  double rel_error = 0;                // (Ā_sim − A_exp) / A_exp, the eq. 6 residual
  bool converged = false;
  int evaluations = 0;
  std::size_t failed_runs = 0;         // twin runs of this condition that failed (not in the means)
  std::string note;
  std::vector<long long> run_ids;      // the stored simulation runs of the chosen point
  // Calibrations at two or more speeds: the rate law's β (rig::sim::RateParams) fitted from
  // the stiffness at each speed (rate_fit.hpp), with those stiffnesses and the measured
  // compression at each speed (the reference speed's are the fields above).
  struct Rate {
    double exponent = 0, se = 0, ci_low = 0, ci_high = 0, raw_exponent = 0;
    std::string note;
    std::vector<double> speeds_mm_min, shear_modulus_pa, compressive_exp_n, compressive_sim_mean_n;
    std::vector<double> compressive_sim_se_n;  // at each speed's G, the seed mean's SE
    std::vector<double> adhesive_exp_n;        // the measured adhesion at each speed
    std::vector<std::string> sources;          // the series behind each speed ("paper Table 11", ...)
  };
  std::optional<Rate> rate;
};

// Piecewise-linear in water content through the calibrated points, held constant
// outside them (no extrapolation beyond the calibrated range: the value at the nearest
// end, and `clamped` says so). Piecewise-linear keeps Δγ monotone where the points are;
// the quadratic fits (paper §3.2.2 offers either) are stored for the report.
struct TextureMapping {
  std::string texture;
  std::vector<double> water_content_pct, surface_energy_j_m2, pull_off_force_n;
  std::vector<double> bed_shear_modulus_pa;  // empty unless every condition has one
  std::vector<double> bed_pull_off_force_n;  // likewise (earlier cohesion fits only)
  std::optional<common::QuadraticFit> surface_energy_quadratic, pull_off_quadratic;  // >= 3 points
  std::vector<double> rate_exponent;  // β per water content; empty unless every condition has one
  // The texture's conditions pooled (rate_fit.hpp: inverse-variance mean, 95 % interval, the
  // spread between conditions); conditions = 0 without a rate fit.
  double pooled_rate_exponent = 0, pooled_rate_se = 0, pooled_rate_ci_low = 0, pooled_rate_ci_high = 0;
  double pooled_rate_between_sd = 0;
  std::size_t pooled_rate_conditions = 0;
};

struct ToolParameters {
  double surface_energy_j_m2 = 0;
  double pull_off_force_n = 0;
  bool clamped = false;  // w outside the calibrated range
  std::optional<double> bed_shear_modulus_pa;  // soil G, if calibrated
  std::optional<double> bed_pull_off_force_n;  // particle–particle f0 (earlier cohesion fits)
  // The rate law (rig::sim::RateParams) of a calibration at two or more speeds: β and the
  // strain rate at which G was fitted (the calibration's reference speed over the cone).
  std::optional<double> rate_exponent;
  double rate_reference_strain_rate_per_s = 0;
  sim::RateLaw rate_acts_on = sim::RateLaw::compressive_resistance;
};

struct Calibration {
  std::string name;
  double penetration_speed_mm_min = 500;  // the reference speed: G is the stiffness there
  // Every speed the calibration fitted (the reference among them); one speed: β not identified.
  std::vector<double> speeds_mm_min;
  double rate_reference_strain_rate_per_s = 0;  // the reference speed over the cone's base diameter
  // What β acts on: the compressive resistance; records from before the choice was stored
  // fitted the soil's stiffness (sim/README.md "Rate law").
  sim::RateLaw rate_acts_on = sim::RateLaw::compressive_resistance;
  std::string method_name;             // the protocol the twin replayed ("paper-500")
  std::size_t seeds = 0;
  double extraction_speedup = 1.0;     // TwinParams::replay.extraction_speedup used
  std::string params_overlay_json;     // extra twin parameters (--params/--set/--apply-to), "{}" if none
  ApplyTo applies_to = ApplyTo::soil;  // TwinOptions::apply_to
  double surface_energy_min_j_m2 = 0, surface_energy_max_j_m2 = 0, pull_off_min_n = 0, pull_off_max_n = 0;
  double rel_tol = 0;
  // The compression fit (compression_search.hpp): on, and its G bounds (0 in records of
  // the earlier cohesion fit, which have its f0_pp bounds instead).
  bool fits_compression = false;
  double bed_shear_modulus_min_pa = 0, bed_shear_modulus_max_pa = 0;
  double bed_pull_off_min_n = 0, bed_pull_off_max_n = 0;
  std::vector<CalibratedCondition> conditions;
  std::vector<TextureMapping> mapping;
  common::FitMetrics adhesion_fit;      // simulated vs measured adhesion over the conditions
  common::FitMetrics compression_fit;   // fitted when fits_compression, else a check (paper §2.7)
  std::size_t evaluations = 0, simulations = 0, beds_settled = 0;
  std::size_t failed_runs = 0;          // runs that failed over the whole search (not in `simulations`)
  double objective = 0;                 // eq. 6
  double wall_s = 0;
  std::string build_id;
  std::string created_at;
  // What the calibration chose among the measured series and left out, in words (e.g. of
  // two methods' series at one condition, which one it took); empty in older records.
  std::vector<std::string> notes;

  // Δγ, f0 for a texture and water content from the mapping; throws std::runtime_error
  // naming the calibration and the textures it has if the texture is not calibrated.
  ToolParameters at(const std::string& texture, double water_content_pct) const;
  // The texture's mapping, nullptr if the texture is not calibrated (`at` throws then).
  const TextureMapping* mapping_for(const std::string& texture) const;
  const CalibratedCondition* condition(const std::string& texture, double water_content_pct) const;
  // The slowest and fastest calibrated speeds (one speed: both the reference).
  double min_speed_mm_min() const;
  double max_speed_mm_min() const;
  // True if the calibration fitted this series: its condition, at one of its speeds, from
  // this source.
  bool used_series(const std::string& texture, double water_content_pct, double speed_mm_min,
                   const std::string& source) const;
};

// Builds `mapping`, `adhesion_fit` and `compression_fit` from `conditions`.
void finish(Calibration& c);

std::string to_json(const Calibration& c);
// Throws std::runtime_error naming the key on a malformed payload.
Calibration calibration_from_json(const std::string& json);

}  // namespace rig::calibration
