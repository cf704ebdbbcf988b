#pragma once
// The control socket's line protocol (one command per line, one reply line each:
// `ok`, `error <why>`, or for `status` a JSON object):
//   garbage RATE | truncate RATE | drop RATE      probabilities 0-1 per frame
//   burst N                                       next transmission: N frames back to back
//   overload on|off | silence on|off | stand-mute on|off
//   drop-stops N                                  the stand ignores its next N stop commands ('s')
//   unplug indicator|stand | replug indicator|stand
//   set KEY VALUE                                 soil law: surface-mm compressive-n ref-depth-mm
//                                                 exponent rate-exponent unload-mm adhesive-n
//                                                 adhesion-rise-mm; indicator: noise-steps
//   specimen TEXTURE WATER                        the soil law's compressive-n and adhesive-n from
//                                                 the paper's Table 10 for that texture and water
//                                                 content, % (linear between its 10, 15, 20, 25 %),
//                                                 and rate-exponent log10 3 unless it was given
//                                                 (flag, file or `set`). The texture may contain
//                                                 spaces: quoted (specimen "sandy loam" 15) or
//                                                 not (specimen sandy loam 15: the last word is
//                                                 the water content); case-insensitive.
//   status                                        JSON line
//   help                                          the list above, on one line
#include <string>
#include <string_view>
#include <variant>

#include "rig/emulate/soil_law.hpp"

namespace rig::emulate {

enum class Port { indicator, stand };
std::string_view to_string(Port p);

enum class ControlVerb {
  garbage, truncate, drop, burst, overload, silence, stand_mute, drop_stops, unplug, replug, set, specimen, status, help
};

struct ControlRequest {
  ControlVerb verb = ControlVerb::status;
  double number = 0.0;  // rate, burst count, set value
  bool on = false;      // on|off verbs
  Port port = Port::indicator;
  std::string key;      // set KEY; specimen TEXTURE (Table 10's spelling; number = water %)
};

// A request, or the text after "error " of the reply.
std::variant<ControlRequest, std::string> parse_control_line(std::string_view line);

// Keys `set` accepts for the soil law; false when `key` is not one of them.
bool set_soil_parameter(SoilLawParams& p, std::string_view key, double value);

std::string_view control_help();

}  // namespace rig::emulate
