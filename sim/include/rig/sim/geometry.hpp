#pragma once
// Exact analytic surfaces (paper §2.6, Table 3): the container's base and inner cylinder
// wall, and the tool — the cone on its cylinder, a convex solid of revolution about the
// z axis — with closest point, outward normal and (kinematic) velocity.
#include <cmath>

#include "rig/common/cone.hpp"

namespace rig::sim {

// Closest-point query result. dist_m: signed distance from the query point to the surface
// (negative inside the solid); normal: unit vector from the surface towards the point
// (outward for a query outside); (cx, cy, cz): the closest surface point.
struct SurfacePoint {
  double dist_m = 0.0;
  double nx = 0.0, ny = 0.0, nz = 1.0;
  double cx = 0.0, cy = 0.0, cz = 0.0;
};

// The tool: a cone of half-angle α with its apex at (0, 0, tip_z) pointing down (−z),
// base radius Rb at tip_z + Hc, continued by a cylinder of radius Rb and length L, closed
// by a flat top. Moves along z only (the stand's crosshead).
class ToolSurface {
 public:
  explicit ToolSurface(const common::ConeGeometry& g);
  void set_tip_z(double z_m) { tip_z_ = z_m; }
  double tip_z() const { return tip_z_; }
  double base_radius_m() const { return rb_; }
  double cone_height_m() const { return hc_; }
  double total_height_m() const { return hc_ + len_; }
  // Quick reject: can a sphere of radius r at (x, y, z) touch the tool?
  bool may_touch(double x, double y, double z, double r) const {
    const double h = z - tip_z_;
    if (h < -r || h > hc_ + len_ + r) return false;
    const double lim = rb_ + r;
    return x * x + y * y < lim * lim;
  }
  SurfacePoint closest(double x, double y, double z) const;
  // Signed distance in the meridian plane (rho >= 0, h = height above the tip).
  SurfacePoint closest_meridian(double rho, double h) const;
  // The highest tip_z at which a sphere (x, y, z, r) touches the tool as it is lowered
  // along the axis; -inf if it never touches (outside the footprint).
  double first_touch_tip_z(double x, double y, double z, double r) const;

 private:
  double tan_a_, sin_a_, cos_a_;
  double rb_, hc_, len_;
  double tip_z_ = 1.0;
};

}  // namespace rig::sim
