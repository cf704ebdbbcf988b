#pragma once
#include <string_view>

namespace rig::common {

// `git describe` of the tree the binary was built from, and the project version:
// recorded with every trial and every simulation run.
std::string_view build_id();
std::string_view version();

}  // namespace rig::common
