#pragma once
// Unit conversions used across SoilRig. SI inside: forces in N, lengths in the unit the
// name carries (`_mm`, `_m`), times in s.

namespace rig::common {

// 1 kgf = 9.80665 N exactly (standard gravity, 3rd CGPM 1901). The CI-600A reports kg
// (i.e. kgf on a load cell); SoilRig stores newtons.
inline constexpr double kStandardGravity_m_s2 = 9.80665;
inline constexpr double kNewtonPerKgf = 9.80665;
// 1 lbf = 0.45359237 kg x 9.80665 m/s^2 (international pound).
inline constexpr double kNewtonPerLbf = 0.45359237 * 9.80665;
// 1 t (metric tonne-force) = 1000 kgf.
inline constexpr double kNewtonPerTonneForce = 1000.0 * 9.80665;

// The rig's indicator (paper Table 2): capacity 100 kgf, resolution 20 gf, overload 150 kgf.
inline constexpr double kIndicatorCapacity_n = 100.0 * kNewtonPerKgf;      // 980.665 N
inline constexpr double kIndicatorResolution_n = 0.020 * kNewtonPerKgf;    // 0.196 N
inline constexpr double kIndicatorOverload_n = 150.0 * kNewtonPerKgf;      // 1471 N
// The most a method may load the cell with, and rigd's default [safety] force_limit_n: 90 %
// of the capacity, a margin for the stop's overrun (the force keeps rising until the
// crosshead stops) below the rated load.
// 0.9 x 980.665 N = 882.5985 N, to the 0.1 N methods are written in (TestMethod's default).
inline constexpr double kLoadCellSafeLimit_n = 882.6;

constexpr double mm_per_min_to_mm_per_s(double v_mm_min) { return v_mm_min / 60.0; }
constexpr double mm_per_min_to_m_per_s(double v_mm_min) { return v_mm_min / 60000.0; }

}  // namespace rig::common
