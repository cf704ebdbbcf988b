#pragma once
// The specimen the emulated soil stands for: a texture and a water content, whose
// compressive and adhesive peaks come from the paper's Table 10 (measured at 500 mm/min
// penetration, 5 mm/min extraction; common/reference/forces_500mm_min.csv, compiled into
// rig::common). Between the tabulated water contents (10, 15, 20, 25 %) both forces are
// linear in the water content; outside the texture's range, no extrapolation. Pure: the
// table is embedded, nothing is read at run time.
#include <string>
#include <string_view>

namespace rig::emulate {

struct SoilSpecimen {
  std::string texture;         // Table 10's spelling ("sandy loam")
  double water_pct = 0.0;      // water content, % (dry basis, paper Table 8)
  double compressive_n = 0.0;  // Table 10 compressive peak at 500 mm/min, N
  double adhesive_n = 0.0;     // Table 10 adhesive peak (magnitude), N
  bool interpolated = false;   // between two rows of the table
};

// Table 10's spelling of `texture` (case-insensitive, surrounding and repeated spaces
// ignored). Throws std::invalid_argument "unknown texture 'X' (Table 10 has: a, b, c)".
std::string table10_texture(std::string_view texture);

// The textures of Table 10, in the table's order, joined by ", ".
std::string table10_textures();

// The specimen of `texture` at `water_pct`. Throws std::invalid_argument for an unknown
// texture (as above) or a water content outside the texture's tabulated range ("water
// content 30 % is outside 10-25 % (Table 10 rows for loam: 10, 15, 20, 25 %)"). Callers
// prefix the message with the flag or command that gave the input.
SoilSpecimen table10_specimen(std::string_view texture, double water_pct);

}  // namespace rig::emulate
