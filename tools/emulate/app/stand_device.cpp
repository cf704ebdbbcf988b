#include "stand_device.hpp"

#include <spdlog/spdlog.h>

namespace rig::emulate {

void StandDevice::on_input(double t_s) {
  const std::string in = port_.read_available();
  if (in.empty()) return;
  // Every byte received, for tests that check what a client sent (`rig probe` sends queries only).
  spdlog::debug("stand: received {:?}", in);
  if (faults_.stand_mute) {
    spdlog::debug("stand: muted, ignoring {} bytes", in.size());
    return;
  }
  for (const StandCommand& c : parser_.feed(in)) execute(c, t_s);
}

void StandDevice::execute(const StandCommand& c, double t_s) {
  Crosshead& ch = world_.crosshead();
  // Enter the current position into the soil history before the motion changes.
  const double force_n = world_.force_at(t_s);
  switch (c.kind) {
    case StandCommandKind::up: ch.move(Direction::up, t_s); break;
    case StandCommandKind::down: ch.move(Direction::down, t_s); break;
    case StandCommandKind::stop:
      ++stops_received_;
      if (faults_.ignore_stops > 0) {  // a stop lost on the line (control: ignore-stops N)
        --faults_.ignore_stops;
        ++stops_ignored_;
        spdlog::info("stand: stop ignored ({} more to ignore)", faults_.ignore_stops);
        break;
      }
      ch.move(Direction::stopped, t_s);
      break;
    case StandCommandKind::set_speed: ch.set_speed_mm_min(c.value, t_s); break;
    case StandCommandKind::programmed_speed: ch.use_programmed_speed(t_s); break;
    case StandCommandKind::zero: ch.zero_travel(t_s); break;
    case StandCommandKind::set_lower_limit: ch.set_lower_limit_mm(c.value, t_s); break;
    case StandCommandKind::set_upper_limit: ch.set_upper_limit_mm(c.value, t_s); break;
    case StandCommandKind::millimetres: break;  // the emulated stand only knows mm
    case StandCommandKind::travel: port_.write(format_travel_reply(ch.displayed_travel_mm(t_s))); break;
    case StandCommandKind::status:
      // Mode letter: 'L' when the stand stopped itself at a travel limit, 'C' otherwise.
      port_.write(format_status_reply(direction_letter(ch.direction()), ch.stopped_at_limit() ? 'L' : 'C'));
      break;
    case StandCommandKind::read_lower_limit: port_.write(format_limit_reply(ch.lower_limit_mm())); break;
    case StandCommandKind::read_upper_limit: port_.write(format_limit_reply(ch.upper_limit_mm())); break;
    case StandCommandKind::read_speed: port_.write(format_speed_reply(ch.speed_mm_min())); break;
    case StandCommandKind::travel_and_force:
      port_.write(format_travel_force_reply(ch.displayed_travel_mm(t_s), force_n));
      break;
  }
}

}  // namespace rig::emulate
