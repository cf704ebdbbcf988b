#pragma once
// A small bed for fast tests: 30 mm × 20 mm container, 2.5 mm spheres, a 12 mm cone.
#include "rig/common/method.hpp"
#include "rig/common/specimen.hpp"
#include "rig/sim/twin.hpp"

namespace rig::sim::testing {

inline common::Specimen small_specimen() {
  common::Specimen s;
  s.label = "small";
  s.texture = "sandy loam";
  s.sand_pct = 73.8; s.silt_pct = 11.8; s.clay_pct = 14.4;
  s.plastic_limit_pct = 9.3; s.liquid_limit_pct = 25.7;
  s.water_content_pct = 10;
  s.container.diameter_mm = 30;
  s.container.height_mm = 20;
  s.height_mm = 15;
  s.dry_mass_g = 1.2 * s.volume_cm3();  // 1.2 g/cm^3
  s.water_mass_g = 0.1 * s.dry_mass_g;
  return s;
}

inline TwinParams small_params() {
  TwinParams p = TwinParams::named("sandy-loam");
  p.bed.particle_radius_m = 2.5e-3;
  p.cone.base_diameter_mm = 12;
  p.cone.cylinder_length_mm = 10;
  p.bed.settle_hold_s = 0.03;
  return p;
}

inline common::TestMethod small_method(double depth_mm = 5.0) {
  common::TestMethod m = *common::find_builtin_method("paper-500");
  m.penetration_depth_mm = depth_mm;
  return m;
}

}  // namespace rig::sim::testing
