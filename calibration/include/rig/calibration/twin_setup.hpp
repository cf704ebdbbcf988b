#pragma once
// How the tools set up the twin for a condition (issue 3): the named parameter set of the
// texture (paper Table 6 for sandy loam, Table 7 "cohesive" for sandy clay loam and loam),
// the user's overlay (--params FILE, --set key=value), the calibrated particle–tool Δγ and
// f0, and the opt-in quasi-static extraction speed-up.
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "rig/common/method.hpp"
#include "rig/calibration/calibration_model.hpp"
#include "rig/common/specimen.hpp"
#include "rig/sim/params.hpp"
#include "rig/sim/twin.hpp"

namespace rig::calibration {

// Which contacts the calibrated surface energy and f0 are applied to:
//  - soil (default): particle-tool AND particle-particle. The paper calibrates "the EEPA
//    parameters" (Table 5) and carries the water-content dependence by the surface energy
//    (section 2.5). In this twin the cone's adhesion during extraction is limited by how
//    strongly the bed holds the particles that stick to the cone, so tool-only parameters
//    saturate far below Table 10 (measured with the extraction sped up x100: 0.3-0.6 N at f0 = -0.15 ... -1 N on loam 25 %,
//    target 2.16 N), while soil-wide ones reach it (1.3-1.7 N at -0.5 N, 2.5-3.8 N at -1.5 N).
//  - tool: particle-tool only, the paper's literal wording in section 2.4.
// Beds are always settled with the texture's base parameters (one bed per seed, reused by
// every evaluation: common random numbers); the calibrated cohesion acts from the start
// of the replay.
struct TwinOptions {
  std::string apply_to = "soil";      // soil | tool
  std::string params_file;            // TOML or JSON overlay (TwinParams::from_file rules)
  std::vector<std::string> set;       // "key=value" overlays, applied after the file
  // TwinParams::replay.extraction_speedup: 1 = the real 5 mm/min (default, no silent
  // speed-up). At x100 the twin's adhesion peak is about 1.7x the real-speed one.
  double extraction_speedup = 1.0;
  // rig::sim refuses a speed-up unless told; this is that explicit permission (stored with
  // the calibration, so replay/validate reuse it).
  bool allow_unvalidated_speedup = false;
  // TwinParams::replay.extraction_window_mm: replay only the first this-many mm of the
  // extraction (0 = the whole stroke). < 0: not given (replay/validate take the
  // calibration's; calibrate takes CalibrateOptions' default).
  double extraction_window_mm = -1.0;
  int threads = 0;                    // seeds in parallel; <= 0: all cores
  std::size_t stored_curve_points = 800;  // curves stored per run (common::decimate)
};

// "sandy loam" -> "sandy-loam" (Table 6); "sandy clay loam", "loam" and anything else ->
// "cohesive" (Table 7 is for the cohesive soils).
std::string twin_set_for_texture(const std::string& texture);

// The twin's parameters for a texture with the options applied and, if given, the tool's
// Δγ and f0. Throws std::invalid_argument (from rig::sim) naming a bad key.
sim::TwinParams twin_params_for(const std::string& texture, const TwinOptions& o,
                                std::optional<ToolParameters> tool = std::nullopt);

// The overlay as one JSON object (for the calibration record): {"file":..., "set":[...]}.
std::string overlay_json(const TwinOptions& o);
TwinOptions options_from_overlay_json(const std::string& json, double extraction_speedup);

// What a replay or validation runs the twin with: the contacts, overlay, speed-up (when
// `speedup_from_calibration`) and extraction window the calibration was made with, unless
// `given` (the command line) says otherwise.
// "extraction at real speed over the first 5 mm" and the like, for the commands' headers.
std::string describe_extraction(const TwinOptions& o);

TwinOptions twin_options_with_calibration(const Calibration& cal, TwinOptions given, bool speedup_from_calibration);

// settle_beds with the base parameters (unless beds_cache already holds them), then
// try_run_on_beds with the tool parameters applied (the twin's "bed parameters differ"
// warning is expected with apply_to = soil and silenced). A seed whose replay fails (a
// particle left the container) is returned in `failed` (the caller reports it) and the
// others go on;
// throws std::runtime_error naming the condition if every seed failed.
sim::BedRuns run_condition(const std::string& texture, const common::Specimen& specimen,
                           const common::TestMethod& method, const TwinOptions& o, const ToolParameters& tool,
                           const std::vector<std::uint64_t>& seeds, std::vector<sim::Bed>* beds_cache = nullptr);

// One line per failed run ("<indent>failed run, left out of the seed mean: seed 7: ...").
void print_failures(const std::vector<sim::FailedRun>& failed, std::ostream& out, const std::string& indent);
void print_failure(const std::string& error, std::ostream& out, const std::string& indent);

// The protocol for a penetration speed: the built-in paper-<speed> if there is one, else
// paper-500 with that speed (named "custom-<speed>").
common::TestMethod method_for_speed(double penetration_speed_mm_min);

// Seeds first_seed, first_seed + 1, ...
std::vector<std::uint64_t> seed_list(std::size_t n, std::uint64_t first_seed = 1);

}  // namespace rig::calibration
