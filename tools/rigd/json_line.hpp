#pragma once
// One line of the control protocol (newline-delimited JSON): compact, and text that is not
// valid UTF-8 (a port name, a driver message) replaced rather than thrown on.
#include <nlohmann/json.hpp>
#include <string>

namespace rig::rigd {

inline std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The reply to a request rigd does not carry out.
inline std::string refusal(const std::string& why) { return json_line({{"ok", false}, {"error", why}}); }

}  // namespace rig::rigd
