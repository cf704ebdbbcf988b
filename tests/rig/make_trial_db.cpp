// Writes a database of completed trials through db::Store directly (no emulated rig), for
// the CLI tests of `rig plot` and `rig report --measured`:
//   sandy loam 10 %, paper-500: three trials (a replicate series);
//   loam 20 %, paper-500: one trial (n = 1: no SD, no CV);
//   sandy loam 10 %, paper-500-deep (paper-500 to 40 mm): one trial (trial 5), a second
//   series at the condition of the first (same texture, water content and speed).
// Each curve has the shape of a real one: compression rising to tens of newtons over the
// 30 mm penetration (paper §2.3), then an adhesion of a fraction of a newton on the way out.
// Usage: rig_test_make_trials DB
#include <cmath>
#include <cstdint>
#include <iostream>

#include "rig/common/method.hpp"
#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"

namespace {

using rig::common::Phase;

// Penetration: F = peak * (depth/D)^1.5 to the depth D; extraction: F = -adhesion *
// sin(pi * lift / 12) over the first 12 mm of lift (most tensile at 6 mm above the depth), then 0.
rig::common::RawTrialData curve(double peak_n, double adhesion_n, double depth_mm = 30.0) {
  rig::common::RawTrialData r;
  const std::int64_t t0 = 1'000'000'000, dt = 10'000'000;
  const double contact = -12.5;
  r.contact_travel_mm = contact;
  r.t0_mono_ns = t0;
  r.phases.push_back({t0 - 50 * dt, Phase::approach});
  r.phases.push_back({t0, Phase::penetration});
  std::int64_t now = t0;
  const int n = 301;
  for (int i = 0; i < n; ++i, now += dt) {
    const double depth = depth_mm * i / (n - 1);
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, peak_n * std::pow(depth / depth_mm, 1.5), true, false, false});
  }
  r.phases.push_back({now, Phase::extraction});
  for (int i = 0; i < n; ++i, now += dt) {
    const double lift = depth_mm * i / (n - 1), depth = depth_mm - lift;
    const double f = lift < 0.5 ? peak_n * (1 - lift / 0.5)  // the cone unloads first
                     : lift < 12.0 ? -adhesion_n * std::sin(3.141592653589793 * (lift - 0.5) / 11.5)
                                   : 0.0;
    r.position.push_back({now, now + 7, contact - depth});
    r.force.push_back({now, now + 7, f, true, false, false});
  }
  r.phases.push_back({now, Phase::return_home});
  return r;
}

void add_trial(rig::db::Store& s, rig::db::Id specimen, rig::db::Id method, double peak_n, double adhesion_n,
               double depth_mm = 30.0) {
  rig::db::TrialStart t;
  t.specimen_id = specimen;
  t.method_id = method;
  const auto id = s.begin_trial(t);
  const auto raw = curve(peak_n, adhesion_n, depth_mm);
  s.append_phases(id, raw.phases);
  s.append_force(id, raw.force);
  s.append_position(id, raw.position);
  s.set_contact(id, raw.contact_travel_mm, raw.t0_mono_ns);
  s.complete_trial(id);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: rig_test_make_trials DB\n";
    return 2;
  }
  auto s = rig::db::Store::open(argv[1]);
  s.set_operator("test");
  const auto method = s.ensure_method(*rig::common::find_builtin_method("paper-500"));
  const auto sandy = s.add_specimen(rig::common::reference_specimen("sandy loam", 10));
  for (auto [peak, adh] : {std::pair{40.0, 0.20}, {44.0, 0.24}, {42.0, 0.19}}) add_trial(s, sandy, method, peak, adh);
  const auto loam = s.add_specimen(rig::common::reference_specimen("loam", 20));
  add_trial(s, loam, method, 65.0, 0.9);
  auto deep = *rig::common::find_builtin_method("paper-500");
  deep.name = "paper-500-deep";
  deep.penetration_depth_mm = 40.0;
  add_trial(s, sandy, s.ensure_method(deep), 58.0, 0.31, 40.0);
  return 0;
}
