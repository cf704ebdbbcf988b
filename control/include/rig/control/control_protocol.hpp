#pragma once
// The control socket's messages: one JSON object per line (newline-delimited), at most
// kMaxMessageBytes. Parsing is pure so it can be fuzzed (tests/fuzz) and unit-tested.
//   {"cmd":"status"}
//   {"cmd":"start","specimen_id":3,"method":"paper-500","operator":"kim"}
//   {"cmd":"abort","reason":"operator"}
//   {"cmd":"subscribe"}            live samples, phases and the end of each trial
//   {"cmd":"stand","action":"up"|"down"|"stop"|"return"}, {"cmd":"stand","action":"jog","mm":-2}
//                                  manual motion (jog: up positive); optional "speed_mm_min"
//   {"cmd":"inject","storage":"readonly"|"full"|"clear"}
//                                  fault injection for the reliability tests (tests/reliability):
//                                  refused unless rigd runs with RIGD_FAULT_INJECTION=1
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "rig/common/result.hpp"

namespace rig::control {

inline constexpr std::size_t kMaxMessageBytes = 4096;

struct StatusRequest {};
struct StartRequest {
  std::int64_t specimen_id = 0;
  std::string method;
  std::string operator_name;
};
struct AbortRequest {
  std::string reason;
};
struct SubscribeRequest {};
struct StandRequest {
  enum class Action { up, down, stop, jog, go_return } action = Action::stop;
  double jog_mm = 0.0;                 // jog only: up positive, non-zero
  std::optional<double> speed_mm_min;  // none: rigd's default for the action
};
struct InjectRequest {
  enum class Storage { readonly, full, clear } storage = Storage::clear;
};

using Request = std::variant<StatusRequest, StartRequest, AbortRequest, SubscribeRequest, InjectRequest, StandRequest>;

// Errors name what is wrong ("missing key 'method'", "message over 4096 bytes", ...).
common::Result<Request> parse_request(std::string_view line);

}  // namespace rig::control
