#include "rig/emulate/stand_protocol.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rig::emulate {

namespace {
std::optional<StandCommandKind> single_letter(char c) {
  switch (c) {
    case 'u': return StandCommandKind::up;
    case 'd': return StandCommandKind::down;
    case 's': return StandCommandKind::stop;
    case 'o': return StandCommandKind::programmed_speed;
    case 'x': return StandCommandKind::travel;
    case 'z': return StandCommandKind::zero;
    case 'p': return StandCommandKind::status;
    case 'v': return StandCommandKind::read_lower_limit;
    case 'w': return StandCommandKind::read_upper_limit;
    case 'a': return StandCommandKind::read_speed;
    case 'i': return StandCommandKind::millimetres;
    case 'n': return StandCommandKind::travel_and_force;
    default: return std::nullopt;
  }
}

// Digits after the decimal point that complete each number: e0500.0 (1), g-007.52 (2).
int decimals_of(char letter) { return letter == 'e' ? 1 : 2; }

// Avoids "-0.00" for values that round to zero.
double tidy(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;
}
}  // namespace

void StandParser::finish_number(std::vector<StandCommand>& out) {
  const char letter = pending_;
  pending_ = 0;
  std::string text;
  text.swap(number_);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    ignored_ += text.size() + 1;
    return;
  }
  StandCommandKind kind = letter == 'e'   ? StandCommandKind::set_speed
                          : letter == 'g' ? StandCommandKind::set_lower_limit
                                          : StandCommandKind::set_upper_limit;
  out.push_back({kind, v});
}

std::vector<StandCommand> StandParser::feed(std::string_view bytes) {
  std::vector<StandCommand> out;
  for (char c : bytes) {
    if (pending_ != 0) {
      const bool sign_ok = (c == '-' || c == '+') && number_.empty() && pending_ != 'e';
      if (sign_ok || (c >= '0' && c <= '9') || (c == '.' && number_.find('.') == std::string::npos)) {
        number_ += c;
        const auto dot = number_.find('.');
        if (dot != std::string::npos &&
            number_.size() - dot - 1 == static_cast<std::size_t>(decimals_of(pending_)))
          finish_number(out);
        continue;
      }
      finish_number(out);  // a non-numeric byte ends the number early ...
    }                      // ... and is then read as a command of its own
    if (c == '\r' || c == '\n' || c == ' ') continue;
    if (c == 'e' || c == 'g' || c == 'h') {
      pending_ = c;
      continue;
    }
    if (auto k = single_letter(c)) out.push_back({*k, 0.0});
    else ++ignored_;
  }
  return out;
}

std::string format_travel_reply(double travel_mm) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f mm\r\n", tidy(travel_mm, 2));
  return buf;
}

std::string format_status_reply(char direction, char mode) {
  return std::string{direction, mode, '\r', '\n'};
}

std::string format_limit_reply(double limit_mm) {
  const double v = tidy(limit_mm, 2);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%06.2f\r\n", v < 0 ? "-" : "", std::fabs(v));
  return buf;
}

std::string format_speed_reply(double speed_mm_min) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%06.1f\r\n", tidy(speed_mm_min, 1));
  return buf;
}

std::string format_travel_force_reply(double travel_mm, double force_n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f mm,%.2f N\r\n", tidy(travel_mm, 2), tidy(force_n, 2));
  return buf;
}

}  // namespace rig::emulate
