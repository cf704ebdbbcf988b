// Fuzzes the control-socket message parser (control/src/control_protocol.cpp,
// rig::control::parse_request): one line from a local client, who may be hostile or buggy.
// Input is split at newlines as the server does (ControlSession::read) and each line is
// parsed. Invariants: nothing throws; a line over kMaxMessageBytes is refused; an error
// has a message; a start request has a positive specimen id and an operator name and
// method of one line of printable text, bounded; an abort reason is bounded and has no
// control character; every text the daemon will put in a JSON reply or
// event (error, reason, operator, method) is valid UTF-8, i.e. dumps without throwing.
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "rig/control/control_protocol.hpp"
#include "fuzz_check.hpp"
#include "rig/common/text.hpp"

using namespace rig::control;

namespace {
bool dumps(const std::string& text) {
  try {
    (void)nlohmann::json(text).dump();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (;;) {
    const auto nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    const auto r = parse_request(line);
    if (!r) {
      FUZZ_CHECK(!r.error().message.empty());
      FUZZ_CHECK(dumps(r.error().message));
    } else {
      FUZZ_CHECK(line.size() <= kMaxMessageBytes);
      if (const auto* s = std::get_if<StartRequest>(&r.value())) {
        FUZZ_CHECK(s->specimen_id > 0);
        FUZZ_CHECK(!rig::common::text_problem(s->operator_name, rig::common::kMaxNameChars));
        FUZZ_CHECK(!rig::common::text_problem(s->method, rig::common::kMaxNameChars));
        FUZZ_CHECK(dumps(s->operator_name) && dumps(s->method));
      }
      if (const auto* a = std::get_if<AbortRequest>(&r.value())) {
        FUZZ_CHECK(a->reason.size() <= 200);
        FUZZ_CHECK(!rig::common::text_problem(a->reason, 200));
        FUZZ_CHECK(dumps(a->reason));
      }
    }
    if (line.size() > kMaxMessageBytes) FUZZ_CHECK(!r);
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  return 0;
}
