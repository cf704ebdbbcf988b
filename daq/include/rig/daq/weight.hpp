#pragma once
// The CI-600A's weight field and unit field (CI-605 manual, RS-232 chapter): 8
// characters with sign and decimal point, space- or zero-padded; unit "kg", " g", "lb"
// or "t ". Pure functions, no I/O.
#include <optional>
#include <string_view>

namespace rig::daq {

enum class WeightUnit { kg, g, lb, t };

// Parses the 8-character weight field. Accepted (right-aligned, as the indicator sends it):
//   leading spaces, then an optional sign '+'/'-', then (tolerated) spaces, then digits with
//   at most one decimal point and at least one digit, up to the last character.
// Examples: "   -0.52", "-0000.52", "    12.3", "000013.5", "+00013.5".
// Rejected ("impossible weights"): no digit, two decimal points, a sign after a digit or
// point, trailing spaces, any other character, a length other than 8.
std::optional<double> parse_weight_field(std::string_view field);

// "kg", " g", "lb", "t " (two bytes, exactly as on the wire).
std::optional<WeightUnit> parse_unit_field(std::string_view field);
std::string_view unit_field(WeightUnit u);  // the inverse, for encoders/emulators
std::string_view unit_name(WeightUnit u);   // "kg", "g", "lb", "t" (for logs and settings)
std::optional<WeightUnit> unit_from_name(std::string_view name);

// The indicator reads a load cell, so its "kg" is kilogram-force: newtons via units.hpp
// (kgf 9.80665 N; g = 1e-3 kgf; lb = 0.45359237 kgf; t = 1000 kgf).
double newtons_per_unit(WeightUnit u);
inline double to_newtons(double weight, WeightUnit u) { return weight * newtons_per_unit(u); }

}  // namespace rig::daq
