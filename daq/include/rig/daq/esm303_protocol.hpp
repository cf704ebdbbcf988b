#pragma once
// Mark-10 ESM303 / ESM301 "PC control" command set (ESM303 user guide): 8N1,
// single lower-case ASCII letters, commands have no terminator; replies are CR LF
// terminated lines (split them with LineFramer). Encoders and reply parsers are pure.
//
// Coordinates: travel as the stand reports it, up positive, down negative; the lower
// limit is therefore the negative `g` value.
#include <optional>
#include <string>
#include <string_view>

#include "rig/common/result.hpp"

namespace rig::daq::esm303 {

// Commands without a reply.
inline constexpr char kUp = 'u';
inline constexpr char kDown = 'd';
inline constexpr char kStop = 's';
inline constexpr char kUseProgrammedSpeed = 'o';
inline constexpr char kZeroTravel = 'z';
inline constexpr char kMillimetres = 'i';
// Queries (one reply line each).
inline constexpr char kRequestTravel = 'x';       // "12.34 mm"
inline constexpr char kRequestStatus = 'p';       // "<dir><mode>", e.g. "DC"
inline constexpr char kReadLowerLimit = 'v';      // like the travel
inline constexpr char kReadUpperLimit = 'w';      // like the travel
inline constexpr char kRequestSpeed = 'a';        // "0500.0"
inline constexpr char kRequestTravelForce = 'n';  // "<travel> mm,<force> N" (see parse_travel_force)

// Speed range of the ESM303 (Mark-10 ESM303 user guide: 0.5 - 1100 mm/min).
inline constexpr double kMinSpeed_mm_min = 0.5;
inline constexpr double kMaxSpeed_mm_min = 1100.0;
// The limit field has 3 integer digits and 2 decimals.
inline constexpr double kMaxLimit_mm = 999.99;

// "e0500.0": 'e', 4 integer digits, '.', 1 decimal. Outside 0.5..1100 -> bad_argument.
common::Result<std::string> encode_set_speed(double mm_min);
// "g-007.52" (lower) / "h010.70" (upper): a '-' for negative values, none for positive
// (as in the command set's two examples), 3 integer digits, '.', 2 decimals.
common::Result<std::string> encode_lower_limit(double travel_mm);
common::Result<std::string> encode_upper_limit(double travel_mm);
inline std::string encode(char command) { return std::string(1, command); }

enum class Direction { up, down, stopped };  // 'U' 'D' 'S'
enum class StandMode { c, l, m };            // 'C' 'L' 'M' (the stand's control mode letter)
struct StandStatus {
  Direction direction = Direction::stopped;
  StandMode mode = StandMode::c;
};

// Reply parsers take one line without its CR LF; surrounding spaces are tolerated.
// "12.34 mm", "-7.52 mm", "0.00mm"; "in" is converted to mm (x 25.4) in case the stand
// was left in inches. Returns the travel in mm.
std::optional<double> parse_travel(std::string_view line);
std::optional<StandStatus> parse_status(std::string_view line);  // exactly 2 letters, e.g. "UC"
std::optional<double> parse_speed(std::string_view line);        // "0500.0" (optional " mm/min")

// Reply to 'n'. The manuals do not fix it; SoilRig's choice: "<travel> mm,<force> <unit>"
// (a comma, optional spaces), unit N, kN, kgF/kgf, gF/gf, lbF/lbf, ozF/ozf; force in N.
struct TravelForce {
  double travel_mm = 0.0;
  double force_n = 0.0;
};
std::optional<TravelForce> parse_travel_force(std::string_view line);

// Emulator side: the reply lines (with CR LF) these parsers accept.
std::string format_travel_reply(double travel_mm);  // "-7.52 mm\r\n"
std::string format_status_reply(StandStatus s);     // "DC\r\n"
std::string format_speed_reply(double mm_min);      // "0500.0\r\n"

}  // namespace rig::daq::esm303
