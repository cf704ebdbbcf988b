#pragma once
// Shared pieces of the rig::db tests: a trial start record and a synthetic trial whose
// peaks are known by construction.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "rig/common/method.hpp"
#include "rig/common/samples.hpp"
#include "rig/db/records.hpp"
#include "rig/db/store.hpp"

namespace rig::test {

// A trial's raw samples into the store as rigd's writer leaves them: phases, force,
// position, and the contact point.
inline void store_raw(db::Store& s, db::Id trial, const common::RawTrialData& raw) {
  s.append_phases(trial, raw.phases);
  s.append_force(trial, raw.force);
  s.append_position(trial, raw.position);
  s.set_contact(trial, raw.contact_travel_mm, raw.t0_mono_ns);
}

// The first `n_samples` force and position samples and `n_phases` phase events: a trial
// that stopped early (aborted, or its penetration never ended).
inline common::RawTrialData cut(common::RawTrialData raw, std::size_t n_samples, std::size_t n_phases) {
  raw.force.resize(n_samples);
  raw.position.resize(n_samples);
  raw.phases.resize(n_phases);
  return raw;
}

inline db::TrialStart start(db::Id specimen, db::Id method, std::string settings_json = "{}") {
  db::TrialStart t;
  t.specimen_id = specimen;
  t.method_id = method;
  t.instrument_settings_json = std::move(settings_json);
  return t;
}

// Penetration 0..30 mm with F = k * depth (peak 30 k at 30 mm), then extraction back to
// the contact point with F = -a sin(pi * (30 - depth) / 30) (most tensile -a at 15 mm).
struct SyntheticTrial {
  common::RawTrialData raw;
  double peak_compressive_n;
  double peak_adhesive_n;
};

inline SyntheticTrial synthetic_trial(double k_n_per_mm = 2.0, double a_n = 1.5, int n_per_phase = 301) {
  SyntheticTrial t;
  auto& r = t.raw;
  const std::int64_t t0 = 1'000'000'000;
  const std::int64_t dt = 10'000'000;  // 10 ms
  const double contact = -12.5;
  r.contact_travel_mm = contact;
  r.t0_mono_ns = t0;
  r.phases.push_back({t0 - 50 * dt, common::Phase::approach});
  r.phases.push_back({t0, common::Phase::penetration});
  std::int64_t now = t0;
  for (int i = 0; i < n_per_phase; ++i, now += dt) {
    const double depth = 30.0 * i / (n_per_phase - 1);
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, k_n_per_mm * depth, true, false, false});
  }
  r.phases.push_back({now, common::Phase::extraction});
  for (int i = 0; i < n_per_phase; ++i, now += dt) {
    const double depth = 30.0 - 30.0 * i / (n_per_phase - 1);
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, -a_n * std::sin(3.141592653589793 * (30.0 - depth) / 30.0), i % 2 == 0, false, true});
  }
  r.phases.push_back({now, common::Phase::return_home});
  t.peak_compressive_n = k_n_per_mm * 30.0;
  t.peak_adhesive_n = a_n;
  return t;
}

}  // namespace rig::test
