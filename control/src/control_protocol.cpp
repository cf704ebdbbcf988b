#include "rig/control/control_protocol.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "rig/common/text.hpp"

namespace rig::control {

namespace {
common::Error bad(const std::string& why) {
  return {std::make_error_code(std::errc::invalid_argument), why};
}
// At most max_bytes of s, cut at a character boundary: s is valid UTF-8 (the JSON parser
// checked it) and so is the result. A cut inside a multi-byte character made the reply's
// JSON dump throw, out of the event loop: one bad line killed rigd (tests/reliability,
// ControlAccess; regression tests/fuzz/regressions/fuzz_control_request/).
std::string utf8_prefix(const std::string& s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) return s;
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return s.substr(0, cut);
}

common::Result<Request> parse_stand(const nlohmann::json& j) {
  auto a = j.find("action");
  if (a == j.end() || !a->is_string()) return bad("missing string key 'action'");
  const std::string v = a->get<std::string>();
  StandRequest s;
  if (v == "up") s.action = StandRequest::Action::up;
  else if (v == "down") s.action = StandRequest::Action::down;
  else if (v == "stop") s.action = StandRequest::Action::stop;
  else if (v == "return") s.action = StandRequest::Action::go_return;
  else if (v == "jog") s.action = StandRequest::Action::jog;
  else return bad("key 'action' must be up, down, stop, jog or return");
  if (s.action == StandRequest::Action::jog) {
    auto mm = j.find("mm");
    if (mm == j.end() || !mm->is_number()) return bad("missing number key 'mm' (jog: up positive)");
    s.jog_mm = mm->get<double>();
    // 999.99 mm: the ESM303's NNN.NN limit field; far beyond any soft limit anyway.
    if (!(std::abs(s.jog_mm) >= 0.01 && std::abs(s.jog_mm) <= 999.99))
      return bad("'mm' must be 0.01 to 999.99 mm up (positive) or down (negative)");
  }
  if (auto sp = j.find("speed_mm_min"); sp != j.end()) {
    if (!sp->is_number()) return bad("key 'speed_mm_min' must be a number");
    s.speed_mm_min = sp->get<double>();
  }
  return Request{s};
}
}  // namespace

common::Result<Request> parse_request(std::string_view line) {
  if (line.size() > kMaxMessageBytes)
    return bad("message over " + std::to_string(kMaxMessageBytes) + " bytes");
  nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return bad("not valid JSON");
  if (!j.is_object()) return bad("not a JSON object");
  auto cmd = j.find("cmd");
  if (cmd == j.end() || !cmd->is_string()) return bad("missing string key 'cmd'");
  const std::string c = cmd->get<std::string>();
  if (c == "status") return Request{StatusRequest{}};
  if (c == "subscribe") return Request{SubscribeRequest{}};
  if (c == "abort") {
    AbortRequest a{"rig abort"};
    if (auto r = j.find("reason"); r != j.end()) {
      if (!r->is_string()) return bad("key 'reason' must be a string");
      // An abort is never refused for its reason: control characters are escaped instead.
      a.reason = utf8_prefix(common::escape_controls(r->get<std::string>()), 200);
    }
    return Request{a};
  }
  if (c == "start") {
    StartRequest s;
    auto id = j.find("specimen_id");
    if (id == j.end() || !id->is_number_integer()) return bad("missing integer key 'specimen_id'");
    s.specimen_id = id->get<std::int64_t>();
    if (s.specimen_id <= 0) return bad("'specimen_id' must be positive");
    auto m = j.find("method");
    if (m == j.end() || !m->is_string()) return bad("missing string key 'method'");
    s.method = m->get<std::string>();
    if (auto p = common::text_problem(s.method, common::kMaxNameChars)) return bad("key 'method': " + *p);
    if (auto o = j.find("operator"); o != j.end()) {
      if (!o->is_string()) return bad("key 'operator' must be a string");
      // Stored with the trial and printed by `rig show`: one line of printable text.
      s.operator_name = o->get<std::string>();
      if (auto p = common::text_problem(s.operator_name, common::kMaxNameChars)) return bad("key 'operator': " + *p);
    }
    return Request{s};
  }
  if (c == "stand") return parse_stand(j);
  if (c == "inject") {
    auto st = j.find("storage");
    if (st == j.end() || !st->is_string()) return bad("missing string key 'storage'");
    const std::string v = st->get<std::string>();
    InjectRequest in;
    if (v == "readonly") in.storage = InjectRequest::Storage::readonly;
    else if (v == "full") in.storage = InjectRequest::Storage::full;
    else if (v == "clear") in.storage = InjectRequest::Storage::clear;
    else return bad("key 'storage' must be readonly, full or clear");
    return Request{in};
  }
  return bad("unknown command '" + common::escape_controls(utf8_prefix(c, 40)) + "' (status, start, abort, subscribe, stand)");
}

}  // namespace rig::control
