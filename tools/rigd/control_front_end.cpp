// rigd's answers to control requests: each one is a call on the object that owns it.
#include "control_front_end.hpp"

#include <variant>

#include "json_line.hpp"
#include "status.hpp"

namespace rig::rigd {

ControlFrontEnd::ControlFrontEnd(boost::asio::io_context& io, const control::Config& cfg, Instruments& instruments,
                                 Storage& storage, TrialSession& trials, MotionSession& motion)
    : cfg_(cfg),
      instruments_(instruments),
      storage_(storage),
      trials_(trials),
      motion_(motion),
      server_(io, [this](const control::Request& r, ControlSession& s) { return handle(r, s.peer_uid()); }) {}

void ControlFrontEnd::listen() { server_.listen(cfg_.socket, cfg_.socket_mode, cfg_.socket_group); }

void ControlFrontEnd::close() { server_.close(); }

// A start or an abort is recorded with the client's uid (SO_PEERCRED, taken by the
// control server at accept) and its passwd name; the operator name it sends is extra.
std::string ControlFrontEnd::handle(const control::Request& req, int peer_uid) {
  if (std::holds_alternative<control::StatusRequest>(req)) return status_json(instruments_, storage_, trials_);
  if (std::holds_alternative<control::SubscribeRequest>(req)) return json_line({{"ok", true}, {"subscribed", true}});
  const db::Caller caller = db::caller_of_uid(peer_uid);
  if (const auto* a = std::get_if<control::AbortRequest>(&req)) return motion_.abort(*a, caller);
  if (const auto* in = std::get_if<control::InjectRequest>(&req)) return storage_.inject(*in);
  if (const auto* st = std::get_if<control::StandRequest>(&req)) return motion_.request(*st, caller);
  return trials_.start(std::get<control::StartRequest>(req), caller);
}

}  // namespace rig::rigd
