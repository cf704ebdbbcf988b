// Fuzzes the cas22 frame grammar: valid <=> parse, parse => prefix_ok for every prefix,
// a parsed frame re-encodes to the same bytes, and the force is finite.
#include <cmath>
#include <string_view>

#include "fuzz_check.hpp"
#include "rig/daq/ci600_frame.hpp"

using namespace rig::daq;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Bytes b(data, size);
  const bool valid = cas22_valid(b);
  const auto f = cas22_parse(b);
  FUZZ_CHECK(valid == f.has_value());
  if (!f) {
    (void)cas22_prefix_ok(b);
    return 0;
  }
  for (std::size_t n = 0; n <= size; ++n) FUZZ_CHECK(cas22_prefix_ok(b.first(n)));
  FUZZ_CHECK(std::isfinite(f->force_n));
  FUZZ_CHECK(f->weight.has_value() || f->overload());
  FUZZ_CHECK(f->weight_text.size() == 8);
  const std::string again = encode_cas22(f->stability, f->net, *f->device_id, *f->lamp, f->weight_text, f->unit);
  FUZZ_CHECK(std::string_view(reinterpret_cast<const char*>(data), size) == again);
  return 0;
}
