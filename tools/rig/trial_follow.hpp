#pragma once
// Following a trial through rigd's events, shared by `rig run` and `rig watch`: the live
// line (phase, travel or depth, force, peaks), the phase changes, and the result line at
// its end.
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

// The live line for one of rigd's "sample" events, without the terminal's control codes:
// the phase and force; in the approach how far the cone has come (and what is left of the
// fast part, and how far the surface is expected, when rigd knows them) instead of a depth;
// from the penetration on the depth and the peaks so far (the adhesive one in extraction).
std::string live_line(const nlohmann::json& sample);

// What `rig run` and `rig watch` say when rigd's connection ends before trial `id` does
// (rigd killed or crashed): nobody may be watching the stand any more.
std::string connection_lost_message(long id);

// "trial 7 completed: compressive 41.2 N, adhesive 1.5 N", with the abort reason in
// parentheses; the same line for the "finished" event and for status's last_trial.
std::string result_line(const nlohmann::json& fin);

}  // namespace rig::cli
