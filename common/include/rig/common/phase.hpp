#pragma once
#include <optional>
#include <string_view>

namespace rig::common {

// Stages of the cone penetration-extraction test (paper §2.3).
// The same names are used by the daemon's state machine, the stored samples and the twin.
enum class Phase {
  idle,
  zeroing,      // indicator zeroed with the cone clear of the soil
  approach,     // moving down until the force passes the contact threshold
  penetration,  // from the contact point to the depth at the penetration speed
  hold,         // optional dwell at depth
  extraction,   // back up at the extraction speed until clear and at baseline
  return_home,  // crosshead back to its park height
  done,
};

std::string_view to_string(Phase p);
std::optional<Phase> phase_from_string(std::string_view s);

}  // namespace rig::common
