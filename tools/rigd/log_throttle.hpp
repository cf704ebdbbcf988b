#pragma once
// One warning for a burst of identical ones: a mute stand times out every query (about 10 a
// second at the 20 ms poll), which logged 852 identical lines in 90 s and buried the
// journal. The first of a message is logged at once; repeats within `window` are counted,
// and the next one after it is logged with the count ("repeated N times in the last W s").
// A different message starts over. Pure: the caller passes the time and does the logging.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace rig::rigd {

class LogThrottle {
 public:
  explicit LogThrottle(std::chrono::milliseconds window = std::chrono::seconds(10)) : window_(window) {}

  // The line to log for `message` at `now_ns` (monotonic), or nothing to log.
  std::optional<std::string> admit(const std::string& message, std::int64_t now_ns) {
    const std::int64_t window_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(window_).count();
    if (message != last_ || now_ns - logged_ns_ >= window_ns) {
      std::string line = message;
      if (message == last_ && suppressed_ > 0)
        line += " (repeated " + std::to_string(suppressed_) + " times in the last " +
                std::to_string((now_ns - logged_ns_) / 1'000'000'000) + " s)";
      last_ = message;
      logged_ns_ = now_ns;
      suppressed_ = 0;
      return line;
    }
    ++suppressed_;
    return std::nullopt;
  }
 private:
  std::chrono::milliseconds window_;
  std::string last_;
  std::int64_t logged_ns_ = 0;
  std::int64_t suppressed_ = 0;
};

}  // namespace rig::rigd
