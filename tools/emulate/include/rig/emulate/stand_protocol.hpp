#pragma once
// Mark-10 ESM303 PC-control command set (ESM303 user guide): single
// lowercase ASCII letters without terminator; `e`, `g`, `h` carry their number right
// after the letter (`e0500.0` speed in mm/min, `g-007.52` lower and `h010.70` upper
// travel limit in mm). An incremental parser, because the bytes may arrive split.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rig::emulate {

enum class StandCommandKind {
  up,               // u
  down,             // d
  stop,             // s
  set_speed,        // eNNNN.N
  programmed_speed, // o
  travel,           // x  -> "-12.34 mm\r\n"
  zero,             // z
  status,           // p  -> "<U|D|S><C|L>\r\n"
  set_lower_limit,  // g[-]NNN.NN
  set_upper_limit,  // h[-]NNN.NN
  read_lower_limit, // v  -> "-007.52\r\n"
  read_upper_limit, // w  -> "010.70\r\n"
  read_speed,       // a  -> "0500.0\r\n"
  millimetres,      // i  (units: mm; no reply)
  travel_and_force, // n  -> "-12.34 mm,5.67 N\r\n"
};

struct StandCommand {
  StandCommandKind kind;
  double value = 0.0;  // for set_speed / set_*_limit
};

class StandParser {
 public:
  // Feeds bytes; returns the commands completed by them. CR, LF and spaces between
  // commands are ignored, as are unknown bytes (counted in ignored_bytes()) and
  // malformed numbers.
  std::vector<StandCommand> feed(std::string_view bytes);
  std::size_t ignored_bytes() const { return ignored_; }

 private:
  void finish_number(std::vector<StandCommand>& out);
  char pending_ = 0;      // 'e', 'g' or 'h' while collecting its number
  std::string number_;
  std::size_t ignored_ = 0;
};

// Reply formats.
std::string format_travel_reply(double travel_mm);                  // "-12.34 mm\r\n"
std::string format_status_reply(char direction, char mode);         // "DC\r\n"
std::string format_limit_reply(double limit_mm);                    // "-007.52\r\n", "010.70\r\n"
std::string format_speed_reply(double speed_mm_min);                // "0500.0\r\n"
std::string format_travel_force_reply(double travel_mm, double force_n);  // "-12.34 mm,5.67 N\r\n"

}  // namespace rig::emulate
