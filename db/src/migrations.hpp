#pragma once
// The schema as numbered migrations. Migration i (1-based) takes user_version i-1 to i.
// Never edit a released migration: append a new one.
#include <string_view>
#include <vector>

namespace rig::db::detail {

const std::vector<std::string_view>& migrations();

}  // namespace rig::db::detail
