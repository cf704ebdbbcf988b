#include "rig/emulate/soil_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rig::emulate {

namespace {
void require(bool ok, const char* key, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("soil law: '") + key + "' " + what);
}
}  // namespace

void SoilLawParams::validate() const {
  require(std::isfinite(surface_mm), "surface-mm", "must be a finite number");
  require(std::isfinite(compressive_n_at_ref) && compressive_n_at_ref >= 0.0, "compressive-n",
          "must be >= 0 N");
  require(std::isfinite(ref_depth_mm) && ref_depth_mm > 0.0, "ref-depth-mm", "must be > 0 mm");
  require(std::isfinite(exponent) && exponent > 0.0, "exponent", "must be > 0");
  require(std::isfinite(rate_exponent) && rate_exponent >= 0.0, "rate-exponent",
          "must be >= 0 (0 = no dependence on the penetration speed)");
  require(std::isfinite(unload_mm) && unload_mm > 0.0, "unload-mm", "must be > 0 mm");
  require(std::isfinite(adhesive_n) && adhesive_n >= 0.0, "adhesive-n", "must be >= 0 N");
  require(std::isfinite(adhesion_rate_per_decade) && std::abs(adhesion_rate_per_decade) <= 1.0,
          "adhesion-rate-per-decade", "must be -1 to 1 (a fraction of adhesive-n; 0 = no dependence on the speed)");
  require(std::isfinite(adhesion_rise_mm) && adhesion_rise_mm > 0.0, "adhesion-rise-mm",
          "must be > 0 mm");
  require(std::isfinite(replicate_sd_pct) && replicate_sd_pct >= 0.0 && replicate_sd_pct <= 30.0, "replicate-sd-pct",
          "must be 0-30 %");
}

double rate_factor(const SoilLawParams& p, double penetration_speed_mm_min) {
  if (p.rate_exponent == 0.0) return 1.0;
  return std::pow(penetration_speed_mm_min / SoilLawParams::kRateRefSpeed_mm_min, p.rate_exponent);
}

double adhesive_force_at_speed_n(const SoilLawParams& p, double penetration_speed_mm_min) {
  if (p.adhesion_rate_per_decade == 0.0) return p.adhesive_n;
  const double decades = std::log10(penetration_speed_mm_min / SoilLawParams::kRateRefSpeed_mm_min);
  return p.adhesive_n * std::max(0.0, 1.0 + p.adhesion_rate_per_decade * decades);
}

double loading_force_n(const SoilLawParams& p, double depth_mm, double penetration_speed_mm_min) {
  if (depth_mm <= 0.0) return 0.0;
  return p.compressive_n_at_ref * rate_factor(p, penetration_speed_mm_min) *
         std::pow(depth_mm / p.ref_depth_mm, p.exponent);
}

namespace {
double effective_unload_mm(const SoilLawParams& p, double max_depth_mm) {
  return std::min(p.unload_mm, max_depth_mm);
}
double decay_length_mm(const SoilLawParams& p, double max_depth_mm) {
  return std::max(adhesive_peak_depth_mm(p, max_depth_mm), p.adhesion_rise_mm);
}
}  // namespace

double adhesive_peak_depth_mm(const SoilLawParams& p, double max_depth_mm) {
  return max_depth_mm - effective_unload_mm(p, max_depth_mm) - p.adhesion_rise_mm;
}

double adhesive_peak_force_n(const SoilLawParams& p, double max_depth_mm, double penetration_speed_mm_min) {
  const double ue = effective_unload_mm(p, max_depth_mm);
  if (max_depth_mm - ue <= 0.0) return 0.0;
  const double a = adhesive_force_at_speed_n(p, penetration_speed_mm_min);
  if (adhesive_peak_depth_mm(p, max_depth_mm) >= p.adhesion_rise_mm) return -a;
  // Shallow cycle: the rise and the decay lines cross at z = (z_max - ue) / 2.
  return -a * (max_depth_mm - ue) / (2.0 * p.adhesion_rise_mm);
}

double soil_force_n(const SoilLawParams& p, double max_depth_mm, double depth_mm, double penetration_speed_mm_min) {
  if (depth_mm <= 0.0) return 0.0;
  if (depth_mm >= max_depth_mm) return loading_force_n(p, depth_mm, penetration_speed_mm_min);
  const double u = max_depth_mm - depth_mm;
  const double ue = effective_unload_mm(p, max_depth_mm);
  if (u <= ue) return loading_force_n(p, max_depth_mm, penetration_speed_mm_min) * (1.0 - u / ue);
  const double rise = (u - ue) / p.adhesion_rise_mm;
  const double decay = depth_mm / decay_length_mm(p, max_depth_mm);
  return -adhesive_force_at_speed_n(p, penetration_speed_mm_min) * std::min({1.0, rise, decay});
}

SoilContact::SoilContact(const SoilLawParams& params, std::uint64_t seed) : params_(params), seed_(seed) {
  params_.validate();
}

SoilLawParams SoilContact::cycle_params() const {
  SoilLawParams p = params_;
  p.compressive_n_at_ref *= factors_.compressive;
  p.adhesive_n *= factors_.adhesive;
  return p;
}

void SoilContact::set_params(const SoilLawParams& params) {
  params.validate();
  params_ = params;
}

double SoilContact::update(double travel_mm, double speed_mm_min) {
  const double z = depth_mm(params_, travel_mm);
  if (z <= 0.0) {
    max_depth_mm_ = 0.0;  // tip out of the soil: the next penetration is a fresh one
    return 0.0;
  }
  if (max_depth_mm_ == 0.0) factors_ = replicate_factors(seed_, penetrations_++, params_.replicate_sd_pct);
  if (z > max_depth_mm_) {
    max_depth_mm_ = z;
    penetration_speed_mm_min_ = speed_mm_min;  // only a downward segment gets deeper
  }
  if (params_.replicate_sd_pct == 0.0) return soil_force_n(params_, max_depth_mm_, z, penetration_speed_mm_min_);
  return soil_force_n(cycle_params(), max_depth_mm_, z, penetration_speed_mm_min_);
}

}  // namespace rig::emulate
