#pragma once
// One line of the control protocol (newline-delimited JSON): compact, and text that is not
// valid UTF-8 (a port name, a driver message) replaced rather than thrown on.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rig::rigd {

inline std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// A value that may not exist (the peak of a phase a trial did not reach): null then.
inline nlohmann::json nullable(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// The reply to a request rigd does not carry out.
inline std::string refusal(const std::string& why) { return json_line({{"ok", false}, {"error", why}}); }

}  // namespace rig::rigd
