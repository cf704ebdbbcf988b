#include "rig/common/time.hpp"

#include <cstdio>
#include <ctime>

namespace rig::common {

std::string iso8601_utc_from_ns(std::int64_t unix_ns) {
  std::int64_t sec = unix_ns / 1'000'000'000;
  std::int64_t ms = (unix_ns % 1'000'000'000) / 1'000'000;
  if (ms < 0) {
    ms += 1000;
    sec -= 1;
  }
  std::time_t tt = static_cast<std::time_t>(sec);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  return iso8601_utc_from_ns(
      std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count());
}

std::int64_t unix_ns_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t monotonic_ns_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace rig::common
