// Fuzzes the CI-600A command-reply grammar ("dd<CMD>\r\n", "!\r\n", "?\r\n").
#include "fuzz_check.hpp"
#include "rig/daq/ci600_command.hpp"

using namespace rig::daq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Bytes b(data, size);
  const auto r = reply_parse(b);
  FUZZ_CHECK(r.has_value() == reply_valid(b));
  if (!r) {
    (void)reply_prefix_ok(b);
    return 0;
  }
  FUZZ_CHECK(size == 3 || size == 6);
  for (std::size_t n = 0; n <= size; ++n) FUZZ_CHECK(reply_prefix_ok(b.first(n)));
  if (r->kind == ReplyKind::echo) {
    FUZZ_CHECK(r->device_id >= 0 && r->device_id <= 99);
    FUZZ_CHECK(r->command.size() == 2);
  }
  return 0;
}
