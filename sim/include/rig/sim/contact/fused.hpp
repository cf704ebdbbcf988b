#pragma once
// Fused multiply-adds, written out. The twin is compiled with -ffp-contract=off so that a
// seed's result depends only on the source's arithmetic, not on where the compiler chooses
// to fuse a·b + c after inlining (sim/CMakeLists.txt). The inner loop's multiply-adds are
// fused here explicitly instead: std::fma rounds once, exactly, on every machine (a
// vfmadd instruction with -march=native, glibc's fma otherwise), so the result is the same
// wherever the line ends up, and the speed of contraction is kept.
#include <cmath>

namespace rig::sim::fused {

// a·b + c, rounded once.
[[gnu::always_inline]] inline double mul_add(double a, double b, double c) { return std::fma(a, b, c); }

// a·b over three components: ax bx + (ay by + az bz).
[[gnu::always_inline]] inline double dot3(double ax, double ay, double az, double bx, double by, double bz) {
  return std::fma(ax, bx, std::fma(ay, by, az * bz));
}

// a·b − c·d (one component of a cross product): a b + (−c d).
[[gnu::always_inline]] inline double mul_sub_mul(double a, double b, double c, double d) {
  return std::fma(a, b, -(c * d));
}

}  // namespace rig::sim::fused
