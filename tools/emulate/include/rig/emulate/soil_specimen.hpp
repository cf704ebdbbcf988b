#pragma once
// The specimen the emulated soil stands for: a texture and a water content, whose
// compressive and adhesive peaks come from the paper's Table 10 (500 mm/min penetration)
// and Table 11 (50 mm/min), both with 5 mm/min extraction (common/reference/
// forces_500mm_min.csv and forces_50mm_min.csv, compiled into rig::common). Between the
// tabulated water contents (10, 15, 20, 25 %) every force is linear in the water content;
// outside the texture's range, no extrapolation. Pure: the tables are embedded, nothing is
// read at run time.
//
// The soil law (soil_law.hpp) plays the two tables at their speeds and a power law between
// them: the specimen's rate terms below make its compressive peak F_500 (v / 500)^b with
// b = ln(F_500 / F_50) / ln 10, and its adhesion linear in log10 of the speed through both
// tables' values.
#include <string>
#include <string_view>

namespace rig::emulate {

struct SoilSpecimen {
  std::string texture;             // Table 10's spelling ("sandy loam")
  double water_pct = 0.0;          // water content, % (dry basis, paper Table 8)
  double compressive_n = 0.0;      // Table 10 compressive peak at 500 mm/min, N
  double adhesive_n = 0.0;         // Table 10 adhesive peak (magnitude), N
  double compressive_50_n = 0.0;   // Table 11 compressive peak at 50 mm/min, N
  double adhesive_50_n = 0.0;      // Table 11 adhesive peak (magnitude), N
  bool interpolated = false;       // between two rows of the tables
};

// b = ln(compressive_n / compressive_50_n) / ln 10: the exponent of the power law through
// both tables' compressive peaks (0.08-0.42 for the paper's twelve conditions). 0 when a
// peak is 0 (no power law through it).
double specimen_rate_exponent(const SoilSpecimen& s);

// (adhesive_n - adhesive_50_n) / adhesive_n: the adhesion's change per decade of
// penetration speed, as a fraction of its 500 mm/min value, so that the adhesion is
// adhesive_n at 500 and adhesive_50_n at 50 mm/min (SoilLawParams::adhesion_rate_per_decade).
// 0 when adhesive_n is 0.
double specimen_adhesion_rate_per_decade(const SoilSpecimen& s);

// Table 10's spelling of `texture` (case-insensitive, surrounding and repeated spaces
// ignored). Throws std::invalid_argument "unknown texture 'X' (Table 10 has: a, b, c)".
std::string table10_texture(std::string_view texture);

// The textures of Table 10, in the table's order, joined by ", ".
std::string table10_textures();

// The specimen of `texture` at `water_pct`, with Tables 10 and 11's values (the tables
// share their conditions). Throws std::invalid_argument for an unknown texture (as above)
// or a water content outside the texture's tabulated range ("water content 30 % is outside
// 10-25 % (Table 10 rows for loam: 10, 15, 20, 25 %)"). Callers prefix the message with the
// flag or command that gave the input.
SoilSpecimen table10_specimen(std::string_view texture, double water_pct);

}  // namespace rig::emulate
