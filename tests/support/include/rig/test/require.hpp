#pragma once
// A test whose precondition is missing (root, a tmpfs mount, a tool) skips on a
// developer's machine, but fails where everything must run for real: CI sets
// RIG_REQUIRE_ALL=1 (.ci/run), so a skip there is a failure, not a pass.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace rig::test {

inline bool require_all() {
  const char* v = std::getenv("RIG_REQUIRE_ALL");
  return v != nullptr && std::string_view(v) == "1";
}

}  // namespace rig::test

// Use as GTEST_SKIP(): `RIG_SKIP_OR_FAIL() << "needs root";` returns from the test, as a
// skip or (RIG_REQUIRE_ALL=1) as a fatal failure with the same message.
#define RIG_SKIP_OR_FAIL()                                                                    \
  return GTEST_MESSAGE_(::rig::test::require_all() ? "RIG_REQUIRE_ALL=1, so this skip fails: " : "", \
                        ::rig::test::require_all() ? ::testing::TestPartResult::kFatalFailure      \
                                                   : ::testing::TestPartResult::kSkip)
