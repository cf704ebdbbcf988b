#include "trial_follow.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace rig::cli {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

FollowEnd follow_trial(ControlClient& c, long id, bool tty, SignalPipe* signals,
                       std::optional<std::chrono::milliseconds> limit) {
  const auto end = limit ? Clock::now() + *limit : Clock::time_point::max();
  const int wake_fd = signals ? signals->fd() : -1;
  bool live_line = false;  // the cursor is on the live line: end it before other output
  auto end_live_line = [&] {
    if (live_line) std::fprintf(stderr, "\n");
    live_line = false;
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
        throw std::runtime_error("rigd closed the connection during trial " + std::to_string(id));
      }
      continue;
    }
    if (ev->value("trial_id", 0L) != id) continue;
    const std::string kind = ev->value("event", "");
    if (kind == "sample" && tty) {
      std::fprintf(stderr, "\r%-12s depth %7.2f mm  force %8.3f N   ", ev->value("phase", "").c_str(),
                   ev->value("depth_mm", 0.0), ev->value("force_n", 0.0));
      live_line = true;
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
