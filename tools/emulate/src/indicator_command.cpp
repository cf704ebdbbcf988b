#include "rig/emulate/indicator_command.hpp"

#include <cctype>
#include <cstdio>

namespace rig::emulate {

IndicatorCommand parse_indicator_command(std::string_view line, int device_id) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  IndicatorCommand c;
  c.text = std::string(line);
  if (line.size() != 4 || !std::isdigit(static_cast<unsigned char>(line[0])) ||
      !std::isdigit(static_cast<unsigned char>(line[1]))) {
    c.kind = IndicatorCommandKind::unknown;
    return c;
  }
  const int id = (line[0] - '0') * 10 + (line[1] - '0');
  if (id != device_id) {
    c.kind = IndicatorCommandKind::other_device;
    return c;
  }
  const std::string_view cmd = line.substr(2);
  if (cmd == "RW") c.kind = IndicatorCommandKind::read_weight;
  else if (cmd == "MZ") c.kind = IndicatorCommandKind::zero;
  else if (cmd == "MT") c.kind = IndicatorCommandKind::tare;
  else c.kind = IndicatorCommandKind::unknown;
  return c;
}

}  // namespace rig::emulate
