#include "rig/sim/geometry.hpp"

#include <algorithm>
#include <limits>

#include "rig/sim/contact/fused.hpp"

namespace rig::sim {

ToolSurface::ToolSurface(const common::ConeGeometry& g)
    : tan_a_(std::tan(g.half_angle_rad())),
      sin_a_(std::sin(g.half_angle_rad())),
      cos_a_(std::cos(g.half_angle_rad())),
      rb_(g.base_radius_mm() * 1e-3),
      hc_(g.cone_height_mm() * 1e-3),
      len_(g.cylinder_length_mm * 1e-3) {}

namespace {
// Closest point on segment (ax,ay)-(bx,by) to (px,py): squared distance, point.
inline double seg_closest(double ax, double ay, double bx, double by, double px, double py,
                          double& qx, double& qy) {
  const double dx = bx - ax, dy = by - ay;
  using fused::mul_add;
  double t = mul_add(px - ax, dx, (py - ay) * dy) / mul_add(dx, dx, dy * dy);
  t = std::clamp(t, 0.0, 1.0);
  qx = mul_add(t, dx, ax);
  qy = mul_add(t, dy, ay);
  return mul_add(px - qx, px - qx, (py - qy) * (py - qy));
}
}  // namespace

SurfacePoint ToolSurface::closest_meridian(double rho, double h) const {
  // Profile polygon (rho, h): tip (0,0) -> cone base (rb,hc) -> cylinder top (rb,hc+len)
  // -> axis (0,hc+len). The axis itself is interior, not a boundary.
  const double ht = hc_ + len_;
  double q[3][2];
  double d2[3];
  d2[0] = seg_closest(0, 0, rb_, hc_, rho, h, q[0][0], q[0][1]);
  d2[1] = seg_closest(rb_, hc_, rb_, ht, rho, h, q[1][0], q[1][1]);
  d2[2] = seg_closest(rb_, ht, 0, ht, rho, h, q[2][0], q[2][1]);
  int k = 0;
  if (d2[1] < d2[k]) k = 1;
  if (d2[2] < d2[k]) k = 2;
  const bool inside = h >= 0 && h <= ht && rho <= rb_ && rho <= h * tan_a_;
  SurfacePoint s;
  s.cx = q[k][0];
  s.cz = q[k][1];
  const double dist = std::sqrt(d2[k]);
  if (inside) {
    // Outward normal of the nearest edge.
    static constexpr double kNone = 0.0;
    (void)kNone;
    if (k == 0) { s.nx = cos_a_; s.nz = -sin_a_; }
    else if (k == 1) { s.nx = 1.0; s.nz = 0.0; }
    else { s.nx = 0.0; s.nz = 1.0; }
    s.dist_m = -dist;
  } else if (dist > 0.0) {
    s.nx = (rho - q[k][0]) / dist;
    s.nz = (h - q[k][1]) / dist;
    s.dist_m = dist;
  } else {
    if (k == 0) { s.nx = cos_a_; s.nz = -sin_a_; }
    else if (k == 1) { s.nx = 1.0; s.nz = 0.0; }
    else { s.nx = 0.0; s.nz = 1.0; }
    s.dist_m = 0.0;
  }
  return s;
}

SurfacePoint ToolSurface::closest(double x, double y, double z) const {
  const double rho = std::sqrt(fused::mul_add(x, x, y * y));
  const SurfacePoint m = closest_meridian(rho, z - tip_z_);
  double ux = 1.0, uy = 0.0;
  if (rho > 1e-15) { ux = x / rho; uy = y / rho; }
  SurfacePoint s;
  s.dist_m = m.dist_m;
  s.nx = m.nx * ux;
  s.ny = m.nx * uy;
  s.nz = m.nz;
  s.cx = m.cx * ux;
  s.cy = m.cx * uy;
  s.cz = m.cz + tip_z_;
  return s;
}

double ToolSurface::first_touch_tip_z(double x, double y, double z, double r) const {
  const double rho = std::sqrt(x * x + y * y);
  if (rho >= rb_ + r) return -std::numeric_limits<double>::infinity();
  // h = z - tip_z. The signed distance to a convex set is convex in h: it falls from
  // >= r at h = -r to < r at h = hc (the cone base level), so bisection finds the first
  // crossing (the tool is lowered onto the bed, paper §2.6).
  double lo = -r, hi = hc_;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (closest_meridian(rho, mid).dist_m >= r) lo = mid;
    else hi = mid;
  }
  return z - lo;
}

}  // namespace rig::sim
