#include "rig/common/build_info.hpp"

namespace rig::common {
std::string_view build_id() { return RIG_BUILD_ID; }
std::string_view version() { return RIG_VERSION; }
}  // namespace rig::common
