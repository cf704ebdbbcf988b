#pragma once
// The one way a contact sub-model refuses a coefficient: std::invalid_argument naming
// `where`.key (e.g. "particle_tool.plasticity_ratio: 1 is outside [0, 1)").
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rig::sim::contact {

[[noreturn]] inline void bad_param(std::string_view where, const char* key, const std::string& why) {
  throw std::invalid_argument(std::string(where) + "." + key + ": " + why);
}
inline std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
inline void require_finite(double v, std::string_view where, const char* key) {
  if (!std::isfinite(v)) bad_param(where, key, "must be a finite number");
}

}  // namespace rig::sim::contact
