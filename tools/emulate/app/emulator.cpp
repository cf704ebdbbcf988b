#include "emulator.hpp"

#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace rig::emulate {

Emulator::Emulator(EmulatorConfig cfg)
    : cfg_(std::move(cfg)),
      faults_(cfg_.faults),
      world_(cfg_.stand, cfg_.soil, cfg_.seed),
      indicator_(cfg_, world_, faults_),
      stand_(cfg_, world_, faults_) {
  if (cfg_.control_path.empty()) cfg_.control_path = "/tmp/rig-emulate-" + std::to_string(::getpid()) + ".sock";
}

Emulator::~Emulator() {
  if (signal_fd_ >= 0) ::close(signal_fd_);
}

double Emulator::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

PtyPort& Emulator::port_of(Port p) { return p == Port::indicator ? indicator_.port() : stand_.port(); }

// SIGINT/SIGTERM arrive on a descriptor, so the loop ends cleanly by itself.
void Emulator::block_signals_into_fd() {
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  signal_fd_ = ::signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
}

// One line per port, then READY (machine-readable, flushed).
void Emulator::print_ports() {
  auto describe = [](PtyPort& p, double absent_s) {
    char absent[64];
    std::snprintf(absent, sizeof absent, "absent-until-%.3gs", absent_s);
    return "pty=" + (p.plugged() ? p.slave_path() : std::string(absent)) + " link=" + (p.link().empty() ? "-" : p.link());
  };
  std::printf("indicator %s format=%s mode=%s device-id=%d baud=%d framing=%s frame-rate=%.2f/s\n",
              describe(indicator_.port(), cfg_.indicator_absent_s).c_str(),
              std::string(to_string(cfg_.indicator.format)).c_str(), std::string(to_string(cfg_.mode)).c_str(),
              cfg_.indicator.device_id, cfg_.baud, cfg_.framing.to_string().c_str(),
              cfg_.mode == OutputMode::stream ? 1.0 / indicator_.stream_period_s() : 0.0);
  const SoilLawParams& soil = world_.contact().params();
  std::printf("stand %s speed=%.1f lower-limit-mm=%.2f upper-limit-mm=%.2f surface-mm=%.2f %s compressive-n=%.3f "
              "adhesive-n=%.3f rate-exponent=%.4f adhesion-rate-per-decade=%.4f replicate-sd-pct=%.1f\n",
              describe(stand_.port(), cfg_.stand_absent_s).c_str(), cfg_.stand.programmed_speed_mm_min,
              cfg_.stand.lower_limit_mm, cfg_.stand.upper_limit_mm, soil.surface_mm, specimen_label().c_str(),
              soil.compressive_n_at_ref, soil.adhesive_n, soil.rate_exponent, soil.adhesion_rate_per_decade,
              soil.replicate_sd_pct);
  std::printf("READY indicator=%s stand=%s control=%s\n", indicator_.port().client_path().c_str(),
              stand_.port().client_path().c_str(), cfg_.control_path.c_str());
  std::fflush(stdout);
}

// A port given --absent-until appears once its time has come (switched on); from then on
// only unplug/replug commands change it.
void Emulator::plug_ports_due(double t) {
  if (!indicator_.port().plugged() && cfg_.indicator_absent_s > 0.0 && t >= cfg_.indicator_absent_s) {
    cfg_.indicator_absent_s = 0.0;
    indicator_.port().plug();
  }
  if (!stand_.port().plugged() && cfg_.stand_absent_s > 0.0 && t >= cfg_.stand_absent_s) {
    cfg_.stand_absent_s = 0.0;
    stand_.port().plug();
  }
}

// One poll round over the signalfd, the pty masters with a reader and the control socket;
// the wait ends at the indicator's next deadline (at most 20 ms) or the duration.
Emulator::Round Emulator::poll_once(std::vector<pollfd>& fds) {
  fds.clear();
  fds.push_back({signal_fd_, POLLIN, 0});
  // A master with nobody on the slave reports hangup all the time: leave it out and
  // look again on the next round (at most 20 ms later).
  const bool ind_in = indicator_.port().has_reader();
  const bool stand_in = stand_.port().has_reader();
  if (ind_in) fds.push_back({indicator_.port().fd(), POLLIN, 0});
  if (stand_in) fds.push_back({stand_.port().fd(), POLLIN, 0});
  const std::size_t control_first = fds.size();
  control_->add_pollfds(fds);

  double wait_s = std::min(0.020, indicator_.next_deadline_s() - now_s());
  if (cfg_.duration_s > 0.0) wait_s = std::min(wait_s, cfg_.duration_s - now_s());
  wait_s = std::max(0.0, wait_s);
  timespec ts{static_cast<time_t>(wait_s), static_cast<long>((wait_s - std::floor(wait_s)) * 1e9)};
  if (::ppoll(fds.data(), fds.size(), &ts, nullptr) < 0) {
    if (errno == EINTR) return Round::go_on;
    spdlog::error("poll: {}", std::strerror(errno));
    return Round::failed;
  }
  if (fds[0].revents & POLLIN) {
    signalfd_siginfo si{};
    if (::read(signal_fd_, &si, sizeof si) > 0) spdlog::info("signal {}: exiting", si.ssi_signo);
    return Round::stop;
  }
  const double t_in = now_s();
  std::size_t i = 1;
  if (ind_in && (fds[i++].revents & POLLIN)) indicator_.on_input(t_in);
  if (stand_in && (fds[i++].revents & POLLIN)) stand_.on_input(t_in);
  // What a writer sent just before it closed the slave is still on the wire (a real
  // stand gets the bytes whether or not the PC keeps the port open): a stop written by a
  // rigd that exits at once must reach the emulated stand too.
  if (!stand_in) stand_.on_input(t_in);
  control_->handle(std::vector<pollfd>(fds.begin() + static_cast<std::ptrdiff_t>(control_first), fds.end()));
  return Round::go_on;
}

int Emulator::run() {
  block_signals_into_fd();
  t0_ = std::chrono::steady_clock::now();
  control_ = std::make_unique<ControlServer>(cfg_.control_path, [this](const std::string& l) { return on_control(l); });
  if (cfg_.indicator_absent_s <= 0.0) indicator_.port().plug();
  if (cfg_.stand_absent_s <= 0.0) stand_.port().plug();
  print_ports();

  std::vector<pollfd> fds;
  for (;;) {
    const double t = now_s();
    if (cfg_.duration_s > 0.0 && t >= cfg_.duration_s) {
      spdlog::info("duration of {} s reached", cfg_.duration_s);
      break;
    }
    plug_ports_due(t);
    indicator_.tick(t);
    stand_.tick(t);
    const Round r = poll_once(fds);
    if (r == Round::failed) return 1;
    if (r == Round::stop) break;
  }
  indicator_.port().unplug();
  stand_.port().unplug();
  control_.reset();
  return 0;
}

std::string Emulator::on_control(const std::string& line) {
  auto parsed = parse_control_line(line);
  if (auto* why = std::get_if<std::string>(&parsed)) return "error " + *why;
  const ControlRequest& r = std::get<ControlRequest>(parsed);
  const double t = now_s();
  switch (r.verb) {
    case ControlVerb::garbage: faults_.garbage_rate = r.number; break;
    case ControlVerb::truncate: faults_.truncate_rate = r.number; break;
    case ControlVerb::drop: faults_.drop_rate = r.number; break;
    case ControlVerb::burst: faults_.burst_frames = static_cast<int>(r.number); break;
    case ControlVerb::overload: faults_.overload = r.on; break;
    case ControlVerb::silence: faults_.silence = r.on; break;
    case ControlVerb::stand_mute: faults_.stand_mute = r.on; break;
    case ControlVerb::unplug: {
      PtyPort& p = port_of(r.port);
      if (!p.plugged()) return "error " + p.name() + " is not plugged in";
      p.unplug();
      break;
    }
    case ControlVerb::replug: {
      PtyPort& p = port_of(r.port);
      if (r.port == Port::indicator) cfg_.indicator_absent_s = 0.0;
      else cfg_.stand_absent_s = 0.0;
      p.unplug();
      try {
        p.plug();
      } catch (const std::exception& e) {
        return std::string("error ") + e.what();
      }
      break;
    }
    case ControlVerb::set: {
      world_.force_at(t);
      if (r.key == "noise-steps") {
        if (r.number < 0) return "error noise-steps must be >= 0";
        indicator_.model().set_noise_steps(r.number);
        break;
      }
      SoilLawParams p = world_.contact().params();
      set_soil_parameter(p, r.key, r.number);
      try {
        world_.contact().set_params(p);
      } catch (const std::exception& e) {
        return std::string("error ") + e.what();
      }
      if (r.key == "rate-exponent") cfg_.rate_exponent_given = true;
      if (r.key == "adhesion-rate-per-decade") cfg_.adhesion_rate_given = true;
      if (r.key == "replicate-sd-pct") cfg_.replicate_sd_given = true;
      break;
    }
    case ControlVerb::specimen: {
      world_.force_at(t);  // the history up to now under the old law
      if (auto why = set_specimen(r.key, r.number)) return "error " + *why;
      break;
    }
    case ControlVerb::move: {
      world_.force_at(t);  // the history up to now at the old motion
      const Direction d = r.direction == 'u' ? Direction::up : r.direction == 'd' ? Direction::down : Direction::stopped;
      world_.crosshead().move(d, t);
      break;
    }
    case ControlVerb::ignore_stops: faults_.ignore_stops = static_cast<int>(r.number); break;
    case ControlVerb::status: return status_json();
    case ControlVerb::help: return std::string(control_help());
  }
  spdlog::info("control: {}", line);
  return "ok";
}

std::string Emulator::specimen_label() const {
  if (!cfg_.specimen) return "specimen=none";
  char water[32];
  std::snprintf(water, sizeof water, "%g", cfg_.specimen->water_pct);
  return "specimen=\"" + cfg_.specimen->texture + "\" water-pct=" + water;
}

std::optional<std::string> Emulator::set_specimen(const std::string& texture, double water_pct) {
  SoilSpecimen spec;
  try {
    spec = table10_specimen(texture, water_pct);
  } catch (const std::invalid_argument& e) {
    return std::string("specimen: ") + e.what();  // parse_control_line checked it already
  }
  // The control command is the latest word: it sets both forces even where flags had
  // given them (`set` afterwards overrides again).
  SoilLawParams p = world_.contact().params();
  p.compressive_n_at_ref = spec.compressive_n;
  p.adhesive_n = spec.adhesive_n;
  if (!cfg_.rate_exponent_given) p.rate_exponent = specimen_rate_exponent(spec);
  if (!cfg_.adhesion_rate_given) p.adhesion_rate_per_decade = specimen_adhesion_rate_per_decade(spec);
  if (!cfg_.replicate_sd_given) p.replicate_sd_pct = kSpecimenReplicateSdPct;
  world_.contact().set_params(p);
  cfg_.specimen = spec;
  return std::nullopt;
}

nlohmann::json Emulator::soil_json() {
  const SoilLawParams& soil = world_.contact().params();
  nlohmann::json spec = nullptr;
  if (cfg_.specimen) {
    spec = {{"texture", cfg_.specimen->texture}, {"water_pct", cfg_.specimen->water_pct},
            {"table10_compressive_n", cfg_.specimen->compressive_n},
            {"table10_adhesive_n", cfg_.specimen->adhesive_n},
            {"table11_compressive_n", cfg_.specimen->compressive_50_n},
            {"table11_adhesive_n", cfg_.specimen->adhesive_50_n}, {"interpolated", cfg_.specimen->interpolated}};
  }
  // The law's compressive force at the reference depth at the speed the crosshead is set
  // to now (what a penetration started now would reach there).
  const double v = world_.crosshead().speed_mm_min();
  return {{"specimen", spec},
          {"surface-mm", soil.surface_mm}, {"compressive-n", soil.compressive_n_at_ref},
          {"ref-depth-mm", soil.ref_depth_mm}, {"exponent", soil.exponent},
          {"rate-exponent", soil.rate_exponent}, {"unload-mm", soil.unload_mm},
          {"adhesive-n", soil.adhesive_n}, {"adhesion-rate-per-decade", soil.adhesion_rate_per_decade},
          {"adhesion-rise-mm", soil.adhesion_rise_mm},
          {"replicate-sd-pct", soil.replicate_sd_pct},
          {"compressive_n_at_ref_depth_and_current_speed", loading_force_n(soil, soil.ref_depth_mm, v)}};
}

std::string Emulator::status_json() {
  const double t = now_s();
  const double force_n = world_.force_at(t);
  Crosshead& ch = world_.crosshead();
  const SoilLawParams& soil = world_.contact().params();
  const SoilLawParams cycle = world_.contact().cycle_params();  // with this replicate's factors
  const IndicatorModel& m = indicator_.model();
  auto port_json = [](PtyPort& p) {
    return nlohmann::json{{"plugged", p.plugged()}, {"pty", p.plugged() ? p.slave_path() : ""},
                          {"link", p.link()}, {"reader", p.has_reader()}};
  };
  const double zmax = world_.cycle_max_depth_mm();
  nlohmann::json j{
      {"t_s", t},
      {"travel_mm", ch.displayed_travel_mm(t)},
      {"absolute_travel_mm", ch.absolute_travel_mm()},
      {"speed_mm_min", ch.speed_mm_min()},
      {"direction", std::string(to_string(ch.direction()))},
      {"at_limit", ch.stopped_at_limit()},
      {"lower_limit_mm", ch.lower_limit_mm()},
      {"upper_limit_mm", ch.upper_limit_mm()},
      {"depth_mm", depth_mm(soil, ch.absolute_travel_mm())},
      {"force_n", force_n},
      {"displayed_force_n", m.displayed_force_n()},
      {"stable", m.stable()},
      {"net", m.net()},
      {"frames_sent", indicator_.frames_sent()},
      {"frames_dropped", indicator_.fault_counters().dropped},
      {"frames_truncated", indicator_.fault_counters().truncated},
      {"garbage_bytes", indicator_.fault_counters().garbage_bytes},
      {"cycle", {{"max_depth_mm", zmax},
                 {"penetration_speed_mm_min", world_.cycle_penetration_speed_mm_min()},
                 {"law_compressive_peak_n", loading_force_n(cycle, zmax, world_.cycle_penetration_speed_mm_min())},
                 {"law_adhesive_peak_n", adhesive_peak_force_n(cycle, zmax, world_.cycle_penetration_speed_mm_min())},
                 {"replicate", world_.contact().penetrations() ? world_.contact().penetrations() - 1 : 0},
                 {"replicate_compressive_factor", world_.contact().replicate().compressive},
                 {"replicate_adhesive_factor", world_.contact().replicate().adhesive}}},
      {"indicator", port_json(indicator_.port())},
      {"stand", port_json(stand_.port())},
      {"faults", {{"garbage", faults_.garbage_rate}, {"truncate", faults_.truncate_rate},
                  {"drop", faults_.drop_rate}, {"burst_pending", faults_.burst_frames},
                  {"overload", faults_.overload}, {"silence", faults_.silence},
                  {"stand_mute", faults_.stand_mute}, {"ignore_stops_pending", faults_.ignore_stops}}},
      {"stops_received", stand_.stops_received()},
      {"stops_ignored", stand_.stops_ignored()},
      {"soil", soil_json()},
  };
  return j.dump();
}

}  // namespace rig::emulate
