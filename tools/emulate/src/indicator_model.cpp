#include "rig/emulate/indicator_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rig::emulate {

double IndicatorSettings::resolution_in_unit() const {
  return resolution > 0.0 ? resolution : default_resolution(unit);
}
double IndicatorSettings::resolution_n() const { return resolution_in_unit() * newtons_per_unit(unit); }

FrameStyle IndicatorSettings::style() const {
  return FrameStyle{format, padding, unit, resolution_in_unit()};
}

void IndicatorSettings::validate() const {
  auto fail = [](const std::string& key, const std::string& why) {
    throw std::invalid_argument("indicator: '" + key + "' " + why);
  };
  if (device_id < 0 || device_id > 99) fail("device-id", "must be 0-99 (two ASCII digits in commands)");
  if (!(resolution >= 0.0) || !std::isfinite(resolution)) fail("resolution", "must be >= 0 (0 = default)");
  if (!(noise_steps >= 0.0)) fail("noise-steps", "must be >= 0");
  if (!(overload_n > 0.0)) fail("overload-kgf", "must be > 0");
}

IndicatorModel::IndicatorModel(const IndicatorSettings& s, std::uint64_t seed) : settings_(s), rng_(seed) {
  settings_.validate();
}

void IndicatorModel::sample(double t_s, double true_force_n) {
  true_force_n_ = true_force_n;
  const double noise_n = settings_.noise_steps * settings_.resolution_n() * noise_(rng_);
  gross_n_ = true_force_n + noise_n - zero_offset_n_;

  window_.emplace_back(t_s, true_force_n);
  while (window_.size() > 1 && window_.front().first < t_s - settings_.stable_window_s) window_.pop_front();
  const auto [lo, hi] = std::minmax_element(window_.begin(), window_.end(),
                                            [](const auto& a, const auto& b) { return a.second < b.second; });
  stable_ = (hi->second - lo->second) < settings_.resolution_n();
}

long long IndicatorModel::counts_of(double force_n) const {
  return std::llround(force_n / settings_.resolution_n());
}

bool IndicatorModel::overloaded() const {
  return forced_overload_ || std::fabs(true_force_n_) > settings_.overload_n;
}

FrameContent IndicatorModel::content() const {
  FrameContent c;
  c.stability = overloaded() ? Stability::overload : (stable_ ? Stability::stable : Stability::unstable);
  c.net = net_;
  c.device_id = static_cast<std::uint8_t>(settings_.device_id);
  c.lamp_extra_bits = settings_.lamp_extra_bits;
  c.counts = counts_of(net_ ? gross_n_ - tare_n_ : gross_n_);
  c.at_zero = counts_of(gross_n_) == 0;
  return c;
}

double IndicatorModel::displayed_force_n() const {
  return static_cast<double>(content().counts) * settings_.resolution_n();
}

bool IndicatorModel::zero() {
  if (!stable_ || overloaded()) return false;
  zero_offset_n_ += gross_n_;
  gross_n_ = 0.0;
  net_ = false;
  tare_n_ = 0.0;
  return true;
}

bool IndicatorModel::tare() {
  if (!stable_ || overloaded()) return false;
  tare_n_ = gross_n_;
  net_ = true;
  return true;
}

}  // namespace rig::emulate
