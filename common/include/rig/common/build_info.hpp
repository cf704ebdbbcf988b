#pragma once
#include <string>
#include <string_view>

namespace rig::common {

// `git describe` of the tree the binary was built from, and the project version:
// recorded with every trial and every simulation run.
std::string_view build_id();
std::string_view version();

// The --version line of rig and rigd: "<program> <version> (git <build_id>)", without the
// parenthesis when the build was not made from a git checkout (build_id "unknown").
std::string version_line(std::string_view program);

}  // namespace rig::common
