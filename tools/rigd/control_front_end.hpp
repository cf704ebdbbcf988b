#pragma once
// The control socket's front end: the server (control_server.hpp) and the translation of
// each request (control_protocol.hpp) into a call on the object that carries it out:
// status (status.hpp), start (TrialSession), abort and stand (MotionSession), inject
// (Storage). It also hands the sessions' events to the socket's subscribers.
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it
#include <boost/asio/io_context.hpp>
#include <string>

#include "rig/control/config.hpp"
#include "control_server.hpp"
#include "events.hpp"
#include "instruments.hpp"
#include "motion_session.hpp"
#include "storage.hpp"
#include "trial_session.hpp"

namespace rig::rigd {

class ControlFrontEnd final : public EventListener {
 public:
  ControlFrontEnd(boost::asio::io_context& io, const control::Config& cfg, Instruments& instruments, Storage& storage,
                  TrialSession& trials, MotionSession& motion);
  void listen();  // [control] socket, socket_mode, socket_group; throws on failure
  void close();
  // The reply line to a request from a client with this uid (SO_PEERCRED).
  std::string handle(const control::Request& r, int peer_uid);

  void event(const std::string& line) override { server_.broadcast(line); }
  bool wants_live() const override { return server_.subscriber_count() > 0; }

 private:
  const control::Config& cfg_;
  Instruments& instruments_;
  Storage& storage_;
  TrialSession& trials_;
  MotionSession& motion_;
  ControlServer server_;
};

}  // namespace rig::rigd
