#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace rig::common {

// ISO 8601 UTC with milliseconds, e.g. 2026-12-12T06:03:00.123Z.
std::string iso8601_utc(std::chrono::system_clock::time_point t);
std::string iso8601_utc_from_ns(std::int64_t unix_ns);
std::int64_t unix_ns_now();
std::int64_t monotonic_ns_now();

}  // namespace rig::common
