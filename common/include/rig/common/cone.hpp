#pragma once
#include <cmath>
#include <numbers>

namespace rig::common {

// The test cone, paper Table 3: SS401 steel, apex ("top") angle 54.4 deg, generatrix
// 35 mm, base diameter 32 mm, on a 32 mm cylinder 30 mm long, Ra 0.85 um.
// The printed "cone area 1.649e-3 m^2" is pi * 15 mm * 35 mm, not the 1.759e-3 m^2 that
// the 16 mm base radius gives; SoilRig uses the base radius 16 mm and derives the rest.
struct ConeGeometry {
  double apex_angle_deg = 54.4;
  double base_diameter_mm = 32.0;
  double cylinder_length_mm = 30.0;

  double half_angle_rad() const { return apex_angle_deg * std::numbers::pi / 360.0; }
  double base_radius_mm() const { return base_diameter_mm / 2.0; }
  // 16 mm / tan(27.2 deg) = 31.1 mm
  double cone_height_mm() const { return base_radius_mm() / std::tan(half_angle_rad()); }
  double generatrix_mm() const { return base_radius_mm() / std::sin(half_angle_rad()); }
  double lateral_area_m2() const {
    return std::numbers::pi * base_radius_mm() * generatrix_mm() * 1e-6;
  }
};

}  // namespace rig::common
