#pragma once
// Everything rig-emulate can be told at start-up. Sources, later wins: built-in
// defaults, the TOML file given with --config, the command-line flags. The TOML keys are
// the long flag names without their section prefix (except `--water`, key `water-pct`),
// grouped in sections:
//
//   indicator-link = "/tmp/rig-ind"      # top level: ports, control socket, run
//   stand-link = "/tmp/rig-stand"
//   control = "/tmp/rig-emulate.sock"
//   duration = 0.0                        # s, 0 = until SIGINT/SIGTERM
//   absent-until = 0.0                    # s, both ports appear only then
//   seed = 1
//   [indicator]   format mode device-id padding unit resolution interval adc-rate baud
//                 framing noise-steps lamp-extra overload-kgf absent-until
//   [stand]       speed lower-limit-mm upper-limit-mm absent-until
//   [soil]        surface-mm compressive-n ref-depth-mm exponent rate-exponent unload-mm
//                 adhesive-n adhesion-rise-mm replicate-sd-pct, and the specimen:
//                 texture water-pct
//   [faults]      garbage truncate drop burst overload silence stand-mute
#include <cstdint>
#include <optional>
#include <string>

#include "rig/emulate/crosshead.hpp"
#include "rig/emulate/faults.hpp"
#include "rig/emulate/indicator_model.hpp"
#include "rig/emulate/line_timing.hpp"
#include "rig/emulate/soil_law.hpp"
#include "rig/emulate/soil_specimen.hpp"

namespace rig::emulate {

// The specimen as given (--texture/--water, [soil] texture/water-pct), each with where it
// came from ("--water", "FILE:LINE: 'soil.water-pct'") for the error messages.
struct SpecimenRequest {
  std::optional<std::string> texture;  // Table 10's spelling (checked when set)
  std::string texture_from;
  std::optional<double> water_pct;
  std::string water_from;
};

enum class OutputMode { stream, command };  // menu 2207: stream, or command type 1
OutputMode parse_output_mode(std::string_view s);
std::string_view to_string(OutputMode m);

struct EmulatorConfig {
  IndicatorSettings indicator;
  OutputMode mode = OutputMode::stream;
  // Menu 2202. The factory default is 50 (2 frames/s); the emulator defaults to 0 (as
  // fast as the A/D) so a 500 mm/min trial gets enough points - pass --interval 50 to
  // play the factory setting.
  int interval_10ms = 0;
  int adc_rate = 100;          // menu 2102, readings/s
  int baud = 9600;             // the CI-605 manual states no factory rate: 9600 8N1 assumed
  Framing framing{};
  // A pty has no line rate: whatever rate the reader sets, the bytes arrive. With
  // line_check the indicator compares the rate its reader set on the pty (the slave's
  // termios, read through the master) with `baud` and, when they differ, garbles what it
  // sends and ignores what it receives, as a UART at the wrong rate would (framing errors).
  bool line_check = false;
  CrossheadSettings stand;
  SoilLawParams soil;
  SpecimenRequest specimen_request;
  // Set by resolve_specimen() when a specimen was given.
  std::optional<SoilSpecimen> specimen;
  // Soil-law keys given explicitly (in the file or as a flag): they win over the values a
  // specimen brings (compressive-n, adhesive-n from Table 10; rate-exponent and
  // adhesion-rate-per-decade through Tables 10 and 11, soil_specimen.hpp).
  bool compressive_n_given = false;
  bool adhesive_n_given = false;
  bool rate_exponent_given = false;
  bool adhesion_rate_given = false;
  bool replicate_sd_given = false;  // replicate-sd-pct (5 % with a specimen, 0 without)
  FaultSettings faults;

  std::string indicator_link;  // symlink to the indicator's pty slave ("" = none)
  std::string stand_link;
  std::string control_path;    // control socket ("" = /tmp/rig-emulate-<pid>.sock)
  double duration_s = 0.0;     // 0 = run until SIGINT/SIGTERM
  double indicator_absent_s = 0.0;  // the port appears only this long after start
  double stand_absent_s = 0.0;
  std::uint64_t seed = 1;      // noise and fault RNG

  // After all sources: looks the specimen up in Table 10 and sets the soil law's
  // compressive-n and adhesive-n from it, its rate-exponent to kPaperRateExponent and its
  // replicate-sd-pct to kSpecimenReplicateSdPct, except where given explicitly. Without a specimen the law is left as configured
  // (rate-exponent 0 unless given). Throws std::invalid_argument naming the input.
  void resolve_specimen();

  // Cross-checks everything; throws std::invalid_argument naming the key.
  void validate() const;
};

// Applies a TOML file over `cfg`. Throws std::runtime_error naming the file, the line and
// the key for unknown keys, wrong types and invalid values.
void apply_toml_file(const std::string& path, EmulatorConfig& cfg);

}  // namespace rig::emulate
