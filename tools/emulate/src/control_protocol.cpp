#include "rig/emulate/control_protocol.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "rig/emulate/soil_specimen.hpp"

namespace rig::emulate {

std::string_view to_string(Port p) { return p == Port::indicator ? "indicator" : "stand"; }

std::string_view control_help() {
  return "commands: garbage RATE | truncate RATE | drop RATE | burst N | overload on|off | "
         "silence on|off | stand-mute on|off | unplug indicator|stand | replug indicator|stand | "
         "set KEY VALUE (surface-mm compressive-n ref-depth-mm exponent rate-exponent unload-mm adhesive-n "
         "adhesion-rate-per-decade adhesion-rise-mm replicate-sd-pct noise-steps) | specimen TEXTURE WATER (e.g. specimen \"sandy loam\" 15) | move up|down|stop | ignore-stops N | status | help";
}

bool set_soil_parameter(SoilLawParams& p, std::string_view key, double value) {
  if (key == "surface-mm") p.surface_mm = value;
  else if (key == "compressive-n") p.compressive_n_at_ref = value;
  else if (key == "ref-depth-mm") p.ref_depth_mm = value;
  else if (key == "exponent") p.exponent = value;
  else if (key == "rate-exponent") p.rate_exponent = value;
  else if (key == "unload-mm") p.unload_mm = value;
  else if (key == "adhesive-n") p.adhesive_n = value;
  else if (key == "adhesion-rate-per-decade") p.adhesion_rate_per_decade = value;
  else if (key == "adhesion-rise-mm") p.adhesion_rise_mm = value;
  else if (key == "replicate-sd-pct") p.replicate_sd_pct = value;
  else return false;
  return true;
}

namespace {
bool parse_number(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// `specimen TEXTURE WATER`, `args` being the text after the verb: a quoted texture, or
// everything before the last word.
std::variant<ControlRequest, std::string> parse_specimen(std::string_view args) {
  const std::string usage = "specimen needs TEXTURE WATER (e.g. specimen \"sandy loam\" 15)";
  args = trim(args);
  std::string_view texture, water;
  if (!args.empty() && args.front() == '"') {
    const auto close = args.find('"', 1);
    if (close == std::string_view::npos) return "specimen: unterminated quote in '" + std::string(args) + "'";
    texture = args.substr(1, close - 1);
    water = trim(args.substr(close + 1));
  } else {
    const auto space = args.find_last_of(" \t");
    if (space == std::string_view::npos) return usage;
    texture = trim(args.substr(0, space));
    water = args.substr(space + 1);
  }
  ControlRequest r;
  r.verb = ControlVerb::specimen;
  if (trim(texture).empty() || water.empty()) return usage;
  if (!parse_number(std::string(water), r.number))
    return "specimen: water content '" + std::string(water) + "' is not a number (" + usage + ")";
  try {
    r.key = table10_specimen(texture, r.number).texture;
  } catch (const std::invalid_argument& e) {
    return std::string("specimen: ") + e.what();
  }
  return r;
}

}  // namespace

std::variant<ControlRequest, std::string> parse_control_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ')) line.remove_suffix(1);
  std::istringstream in{std::string(line)};
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  if (w.empty()) return std::string("empty command (try help)");
  const std::string& verb = w[0];
  if (verb == "specimen") return parse_specimen(trim(line).substr(verb.size()));
  ControlRequest r;
  auto nargs = [&](std::size_t n) -> bool { return w.size() == n + 1; };

  if (verb == "garbage" || verb == "truncate" || verb == "drop") {
    r.verb = verb == "garbage" ? ControlVerb::garbage : verb == "truncate" ? ControlVerb::truncate : ControlVerb::drop;
    if (!nargs(1) || !parse_number(w[1], r.number) || r.number < 0.0 || r.number > 1.0)
      return verb + " needs a rate between 0 and 1";
    return r;
  }
  if (verb == "burst") {
    r.verb = ControlVerb::burst;
    if (!nargs(1) || !parse_number(w[1], r.number) || r.number < 1 || r.number > 10000 ||
        r.number != std::floor(r.number))
      return std::string("burst needs a frame count 1-10000");
    return r;
  }
  if (verb == "overload" || verb == "silence" || verb == "stand-mute") {
    r.verb = verb == "overload" ? ControlVerb::overload : verb == "silence" ? ControlVerb::silence : ControlVerb::stand_mute;
    if (!nargs(1) || (w[1] != "on" && w[1] != "off")) return verb + " needs on or off";
    r.on = w[1] == "on";
    return r;
  }
  if (verb == "unplug" || verb == "replug") {
    r.verb = verb == "unplug" ? ControlVerb::unplug : ControlVerb::replug;
    if (!nargs(1) || (w[1] != "indicator" && w[1] != "stand")) return verb + " needs indicator or stand";
    r.port = w[1] == "indicator" ? Port::indicator : Port::stand;
    return r;
  }
  if (verb == "set") {
    r.verb = ControlVerb::set;
    if (!nargs(2) || !parse_number(w[2], r.number)) return std::string("set needs KEY VALUE (a number)");
    r.key = w[1];
    SoilLawParams probe;
    if (r.key != "noise-steps" && !set_soil_parameter(probe, r.key, r.number))
      return "set: unknown key '" + r.key + "'";
    return r;
  }
  if (verb == "move") {
    r.verb = ControlVerb::move;
    if (!nargs(1) || (w[1] != "up" && w[1] != "down" && w[1] != "stop")) return std::string("move needs up, down or stop");
    r.direction = w[1][0];
    return r;
  }
  if (verb == "ignore-stops") {
    r.verb = ControlVerb::ignore_stops;
    if (!nargs(1) || !parse_number(w[1], r.number) || r.number < 0 || r.number > 1000 || r.number != std::floor(r.number))
      return std::string("ignore-stops needs a count 0-1000");
    return r;
  }
  if ((verb == "status" || verb == "help") && nargs(0)) {
    r.verb = verb == "status" ? ControlVerb::status : ControlVerb::help;
    return r;
  }
  return "unknown command '" + std::string(line) + "' (try help)";
}

}  // namespace rig::emulate
