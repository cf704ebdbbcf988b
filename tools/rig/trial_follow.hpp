#pragma once
// Following a trial through rigd's events, shared by `rig run` and `rig watch`: the live
// line (phase, depth, force), the phase changes, and the result line at its end.
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "control_client.hpp"
#include "signal_pipe.hpp"

namespace rig::cli {

struct FollowEnd {
  std::optional<nlohmann::json> finished;  // the trial's "finished" event
  std::optional<int> signal;               // a signal that came first
  bool timed_out() const { return !finished && !signal; }
};

// Shows trial `id` until its "finished" event, a signal on `signals` (may be null), or
// `limit`. The live line goes to stderr (one updating line on a terminal). Throws when
// rigd closes the connection. The client must be subscribed.
FollowEnd follow_trial(ControlClient& c, long id, bool tty, SignalPipe* signals,
                       std::optional<std::chrono::milliseconds> limit = std::nullopt);

// "trial 7 completed: compressive 41.2 N, adhesive 1.5 N", with the abort reason in
// parentheses; the same line for the "finished" event and for status's last_trial.
std::string result_line(const nlohmann::json& fin);

}  // namespace rig::cli
