#pragma once
// The CI-600A's measuring chain as the emulator plays it: A/D samples of the load-cell
// force (plus Gaussian noise), the zero and tare keys, the division, the stability and
// overload flags. Time is passed in explicitly (seconds on a monotonic clock) so the
// model is deterministic and testable.
#include <cstdint>
#include <deque>
#include <random>
#include <string>

#include "rig/emulate/indicator_format.hpp"

namespace rig::emulate {

struct IndicatorSettings {
  FrameFormat format = FrameFormat::cas22;  // menu 2206
  Padding padding = Padding::space;
  WeightUnit unit = WeightUnit::kg;
  double resolution = 0.0;         // display division in `unit`; 0 = default_resolution(unit)
  int device_id = 0;               // 0-99: binary in the 22-byte frame, "dd" in commands
  std::uint8_t lamp_extra_bits = 0x04;  // see indicator_format.hpp (the capture's 0xC5)
  double noise_steps = 0.5;        // load-cell noise, standard deviation in divisions
  double overload_n = 150.0 * 9.80665;  // 150 kgf: the capacity of the rig's indicator
  double stable_window_s = 0.100;  // ST when the force moved less than one division in it

  double resolution_in_unit() const;
  double resolution_n() const;  // one division in newtons (0.196 N for 0.02 kg)
  FrameStyle style() const;
  void validate() const;        // throws std::invalid_argument naming the key
};

class IndicatorModel {
 public:
  IndicatorModel(const IndicatorSettings& s, std::uint64_t seed);

  // One A/D conversion at time t_s of the true load-cell force (newtons, compression
  // positive). Stability is judged on the noise-free force - the emulator's stand-in for
  // the indicator's filtered motion detector - so a steady load reads ST although the
  // last digit flickers with the noise.
  void sample(double t_s, double true_force_n);

  // The frame for the latest sample.
  FrameContent content() const;
  std::string frame() const { return encode_frame(settings_.style(), content()); }

  bool stable() const { return stable_; }
  bool overloaded() const;
  // Zero key (command MZ): false (cannot execute: "!") when unstable or overloaded.
  // Zeroing also cancels a tare (back to gross).
  bool zero();
  // Tare key (command MT): false when unstable or overloaded; switches to net.
  bool tare();

  void set_forced_overload(bool on) { forced_overload_ = on; }
  bool forced_overload() const { return forced_overload_; }
  void set_noise_steps(double sd) { settings_.noise_steps = sd; }

  double last_true_force_n() const { return true_force_n_; }
  // Displayed value in newtons (net or gross, after zero, quantized), for `status`.
  double displayed_force_n() const;
  bool net() const { return net_; }
  const IndicatorSettings& settings() const { return settings_; }

 private:
  long long counts_of(double force_n) const;

  IndicatorSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::deque<std::pair<double, double>> window_;  // (t_s, true force) over stable_window_s
  double true_force_n_ = 0.0;
  double gross_n_ = 0.0;      // noisy force minus the zero offset
  double zero_offset_n_ = 0.0;
  double tare_n_ = 0.0;
  bool net_ = false;
  bool stable_ = true;
  bool forced_overload_ = false;
};

}  // namespace rig::emulate
