#pragma once
// Replicate scatter of the emulated soil: each penetration (a new replicate: the tip came
// from above the surface) gets its own factors on the compressive and the adhesive peak,
// so the replicates of one condition differ as a lab series does. Pure: the factors are a
// function of (seed, penetration index, SD) only, never of timing, so one seed gives the
// same series on every run.
//
// The SD is the emulator's choice, not a measured one: Table 10 gives no SD (the paper
// says ten replicates per condition, §2.3, but prints means only). The default with a
// specimen, 5 %, is of the order of the paper's statement that adhesion changed by less
// than 5 % between speeds (§3.1), i.e. the scatter a difference had to beat.
#include <cstdint>

namespace rig::emulate {

// Default replicate SD with a specimen (--texture), % of the peak.
inline constexpr double kSpecimenReplicateSdPct = 5.0;

struct ReplicateFactors {
  double compressive = 1.0;  // multiplies compressive-n for that penetration
  double adhesive = 1.0;     // multiplies adhesive-n
};

// Factors 1 + sd_pct/100 * z, z standard normal (two independent draws, Box-Muller on a
// splitmix64 hash of seed and penetration index), z clipped to +-3 so no factor is
// negative for SDs up to 33 %. sd_pct 0: exactly {1, 1}.
ReplicateFactors replicate_factors(std::uint64_t seed, std::uint64_t penetration, double sd_pct);

}  // namespace rig::emulate
