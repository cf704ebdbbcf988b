#include "rig/common/build_info.hpp"

namespace rig::common {
std::string_view build_id() { return RIG_BUILD_ID; }
std::string_view version() { return RIG_VERSION; }

std::string version_line(std::string_view program) {
  std::string line = std::string(program) + " " + std::string(version());
  if (build_id() != "unknown") line += " (git " + std::string(build_id()) + ")";
  return line;
}
}  // namespace rig::common
