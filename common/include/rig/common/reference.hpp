#pragma once
// The paper's tables shipped with SoilRig (common/reference/, README.md there):
// embedded copies, parsers, and the reference specimens (Tables 1 + 8).
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/specimen.hpp"

namespace rig::common {

// The embedded copy of a reference file ("forces_500mm_min.csv", ...); throws
// std::invalid_argument naming the known files if there is none of that name.
std::string_view reference_csv(std::string_view file_name);
std::vector<std::string> reference_files();

// One row of a force table shaped like Table 10 (forces_500mm_min.csv):
// texture,water_content_pct,penetration_speed_mm_min,extraction_speed_mm_min,
// compressive_force_N,adhesive_force_N [,compressive_sd_N,adhesive_sd_N,n] (optional).
struct ForceRow {
  std::string texture;
  double water_content_pct = 0;
  double penetration_speed_mm_min = 0;
  double extraction_speed_mm_min = 0;
  double compressive_n = 0;
  double adhesive_n = 0;  // magnitude of the most tensile force, positive (paper, analysis.hpp)
  double compressive_sd_n = -1, adhesive_sd_n = -1;  // < 0: not given
  int n = 0;                                         // 0: not given
};

// Throws std::runtime_error naming `where`, the line and the column on a missing column
// or a bad number.
std::vector<ForceRow> parse_force_table(std::string_view csv_text, std::string_view where);

// Table 8 rows joined with Table 1 (texture fractions, Atterberg limits): the specimen
// of each texture x water content, labelled "paper Table 8 <texture> <w> %".
std::vector<common::Specimen> reference_specimens();
// The one for a condition; throws std::invalid_argument if there is none.
common::Specimen reference_specimen(std::string_view texture, double water_content_pct);
// The twin's specimen for a series between Table 8's water contents (a held-out series at,
// say, 17.5 %): dry mass and height linear in water content between the texture's two rows
// around it, water mass from the dry mass (dry basis), labelled "interpolated". The exact
// row where there is one; std::invalid_argument outside the texture's range (no
// extrapolation of a bed).
common::Specimen reference_specimen_at(std::string_view texture, double water_content_pct);

// Tables 12 and 13 (edem_calibration.csv): the paper's own calibration, for comparison.
struct PaperCalibrationRow {
  std::string texture;
  double water_content_pct = 0;
  double surface_energy_as_printed = 0;  // "J·m⁻¹" as printed: see README, never used as Δγ
  double compressive_exp_n = 0, compressive_dem_n = 0;
  double pull_off_force_n = 0;
  double adhesive_exp_n = 0, adhesive_dem_n = 0;
};
std::vector<PaperCalibrationRow> paper_calibration();

// Canonical spelling of the paper's textures (case/space-insensitive match); unknown
// textures come back trimmed and lower-cased.
std::string normalize_texture(std::string_view t);

}  // namespace rig::common
