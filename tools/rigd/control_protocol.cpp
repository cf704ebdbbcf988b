#include "control_protocol.hpp"

#include <nlohmann/json.hpp>

namespace rig::rigd {

namespace {
common::Error bad(const std::string& why) {
  return {std::make_error_code(std::errc::invalid_argument), why};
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
      a.reason = r->get<std::string>().substr(0, 200);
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
    if (auto o = j.find("operator"); o != j.end()) {
      if (!o->is_string()) return bad("key 'operator' must be a string");
      s.operator_name = o->get<std::string>().substr(0, 100);
    }
    return Request{s};
  }
  return bad("unknown command '" + c.substr(0, 40) + "' (status, start, abort, subscribe)");
}

}  // namespace rig::rigd
