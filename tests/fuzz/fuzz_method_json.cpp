// Fuzzes the test-method JSON reader (common/src/method_io.cpp, rig::common::method_from_json),
// which reads methods back from the database and from `rig method add`.
// Invariants: it returns a method that passes validate() and survives a to_json round
// trip unchanged, or throws std::invalid_argument (the documented error). Any other
// exception, a crash or a sanitizer report (e.g. a float->int conversion out of range)
// is a finding.
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "rig/common/method.hpp"

using namespace rig::common;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  TestMethod m;
  try {
    m = method_from_json(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  validate(m);  // must not throw: method_from_json validated it
  const std::string once = to_json(m);
  const TestMethod back = method_from_json(once);
  FUZZ_CHECK(to_json(back) == once);
  return 0;
}
