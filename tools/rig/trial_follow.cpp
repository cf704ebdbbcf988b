#include "trial_follow.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace rig::cli {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::string printed(const char* fmt, auto... args) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// A number of the event, or nothing when rigd left it out or sent null.
std::optional<double> number(const json& ev, const char* key) {
  if (ev.contains(key) && ev[key].is_number()) return ev[key].get<double>();
  return std::nullopt;
}

// In the approach the depth is 0 (no contact yet): how far down instead, and how far to go.
std::string approach_progress(const json& ev) {
  std::string s = printed("%6.2f mm down", number(ev, "approach_mm").value_or(0.0));
  if (auto fast_left = number(ev, "fast_left_mm")) s += printed(" (fast, %.2f mm to go)", *fast_left);
  else if (auto most = number(ev, "max_approach_mm")) s += printed(" of at most %.0f mm", *most);
  if (auto to_surface = number(ev, "surface_in_mm")) {
    if (*to_surface >= 0) s += printed(", surface expected in %.2f mm", *to_surface);
    else s += printed(", %.2f mm past the expected surface", -*to_surface);
  }
  return s;
}

}  // namespace

std::string live_line(const json& ev) {
  const std::string phase = ev.value("phase", "");
  std::string s = printed("%-12s ", phase.c_str());
  if (phase == "approach") s += approach_progress(ev);
  else if (phase != "zeroing") s += printed("depth %6.2f mm", number(ev, "depth_mm").value_or(0.0));
  s += printed("  force %8.3f N", number(ev, "force_n").value_or(0.0));
  if (auto peak = number(ev, "compressive_peak_n")) s += printed("  peak %.3f N", *peak);
  if (auto adhesive = number(ev, "adhesive_peak_n")) s += printed("  adhesive peak %.3f N", *adhesive);
  return s;
}

std::string connection_lost_message(long id) {
  return "rigd closed the connection during trial " + std::to_string(id) +
         ": the stand may still be moving. Press its STOP key now; rigd stops the stand first thing "
         "when it starts again (under systemd half a second after the crash), or run `rig stand stop` once `rig status` "
         "answers";
}

FollowEnd follow_trial(ControlClient& c, long id, bool tty, SignalPipe* signals,
                       std::optional<std::chrono::milliseconds> limit) {
  const auto end = limit ? Clock::now() + *limit : Clock::time_point::max();
  const int wake_fd = signals ? signals->fd() : -1;
  bool on_live_line = false;  // the cursor is on the live line: end it before other output
  auto end_live_line = [&] {
    if (on_live_line) std::fprintf(stderr, "\n");
    on_live_line = false;
  };
  for (;;) {
    if (signals)
      if (auto sig = signals->take()) {
        end_live_line();
        return {std::nullopt, sig};
      }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) {
      end_live_line();
      return {};
    }
    auto ev = c.next(static_cast<int>(std::min<long long>(left.count(), 2000)), wake_fd);
    if (!ev) {
      if (c.closed()) {
        end_live_line();
        throw std::runtime_error(connection_lost_message(id));
      }
      continue;
    }
    if (ev->value("trial_id", 0L) != id) continue;
    const std::string kind = ev->value("event", "");
    if (kind == "sample" && tty) {
      // \r back to the line's start, ESC[K: clear what a longer line before left.
      std::fprintf(stderr, "\r%s\x1b[K", live_line(*ev).c_str());
      on_live_line = true;
    } else if (kind == "phase") {
      end_live_line();
      std::fprintf(stderr, "[%s]\n", ev->value("phase", "").c_str());
    } else if (kind == "finished") {
      end_live_line();
      return {*ev, std::nullopt};
    }
  }
}

std::string result_line(const json& fin) {
  std::ostringstream o;
  const std::string reason = fin.value("reason", "");
  // A peak of a phase the trial did not reach is null in rigd's event: "–", not 0.
  auto peak = [&fin](const char* key) {
    std::ostringstream v;
    if (fin.contains(key) && fin[key].is_number()) v << fin[key].get<double>() << " N";
    else v << "–";
    return v.str();
  };
  o << "trial " << fin.value("trial_id", fin.value("id", 0L)) << " " << fin.value("status", "") << ": compressive "
    << peak("compressive_n") << ", adhesive " << peak("adhesive_n")
    << (reason.empty() ? "" : " (" + reason + ")");
  return o.str();
}

}  // namespace rig::cli
