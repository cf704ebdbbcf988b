#pragma once
// Which contacts a calibration's surface energy and f0 belong to (TwinOptions::apply_to).
// The strings are those of the stored calibration record and of `--apply-to`.
#include <string_view>

namespace rig::calibration {

enum class ApplyTo {
  soil,  // particle-tool and particle-particle (the default)
  tool,  // particle-tool only
};

std::string_view to_string(ApplyTo a);
// "soil" or "tool"; throws std::invalid_argument naming the accepted values otherwise.
ApplyTo parse_apply_to(std::string_view s);

}  // namespace rig::calibration
