// A burst of identical warnings (a mute stand's reply timeouts) becomes one line per window
// with the count of the ones it stood for.
#include <gtest/gtest.h>

#include "log_throttle.hpp"

using rig::rigd::LogThrottle;

namespace {
constexpr std::int64_t kS = 1'000'000'000;
}

TEST(LogThrottle, IdenticalWarningsAreCountedNotRepeated) {
  LogThrottle t(std::chrono::seconds(10));
  // A mute stand at the 20 ms poll: a timeout every 200 ms for 90 s (450 of them).
  int logged = 0;
  std::string last;
  for (std::int64_t i = 0; i < 450; ++i)
    if (auto line = t.admit("no answer to 'x' within 200 ms", i * kS / 5)) {
      ++logged;
      last = *line;
    }
  EXPECT_EQ(logged, 9);  // at 0, 10, ..., 80 s
  EXPECT_EQ(last, "no answer to 'x' within 200 ms (repeated 49 times in the last 10 s)");
}

TEST(LogThrottle, ADifferentMessageIsLoggedAtOnce) {
  LogThrottle t(std::chrono::seconds(10));
  EXPECT_EQ(t.admit("a", 0), "a");
  EXPECT_FALSE(t.admit("a", kS));
  EXPECT_EQ(t.admit("b", 2 * kS), "b");
  EXPECT_EQ(t.admit("a", 3 * kS), "a");  // not a repeat of the last one: no count
  EXPECT_EQ(t.admit("a", 13 * kS), "a");  // nothing was suppressed: no count either
}
