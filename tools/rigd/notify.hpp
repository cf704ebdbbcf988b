#pragma once
// systemd notification (sd_notify(3)): READY=1, WATCHDOG=1, STOPPING=1, STATUS=...
// Without NOTIFY_SOCKET (run by hand) every call is a no-op.
#include <chrono>
#include <optional>
#include <string>

namespace rig::rigd {

void notify(const std::string& state);
// The watchdog interval systemd asks for (WATCHDOG_USEC for this pid), if any.
std::optional<std::chrono::microseconds> watchdog_interval();

}  // namespace rig::rigd
