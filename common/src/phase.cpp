#include "rig/common/phase.hpp"

#include <array>
#include <utility>

namespace rig::common {
namespace {
constexpr std::array<std::pair<Phase, std::string_view>, 8> kNames{{
    {Phase::idle, "idle"},
    {Phase::zeroing, "zeroing"},
    {Phase::approach, "approach"},
    {Phase::penetration, "penetration"},
    {Phase::hold, "hold"},
    {Phase::extraction, "extraction"},
    {Phase::return_home, "return"},
    {Phase::done, "done"},
}};
}  // namespace

std::string_view to_string(Phase p) {
  for (const auto& [ph, name] : kNames)
    if (ph == p) return name;
  return "unknown";
}

std::optional<Phase> phase_from_string(std::string_view s) {
  for (const auto& [ph, name] : kNames)
    if (name == s) return ph;
  return std::nullopt;
}

}  // namespace rig::common
