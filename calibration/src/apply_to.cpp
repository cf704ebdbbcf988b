#include "rig/calibration/apply_to.hpp"

#include <stdexcept>
#include <string>

namespace rig::calibration {

std::string_view to_string(ApplyTo a) { return a == ApplyTo::tool ? "tool" : "soil"; }

ApplyTo parse_apply_to(std::string_view s) {
  if (s == "soil") return ApplyTo::soil;
  if (s == "tool") return ApplyTo::tool;
  throw std::invalid_argument("--apply-to must be 'soil' or 'tool' (got '" + std::string(s) + "')");
}

}  // namespace rig::calibration
