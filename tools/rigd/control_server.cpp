#include "control_server.hpp"

#include <grp.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace rig::rigd {

namespace asio = boost::asio;
using asio::local::stream_protocol;

ControlServer::ControlServer(asio::io_context& io, Handler handler, ControlLimits limits)
    : io_(io), handler_(std::move(handler)), limits_(limits), accept_retry_timer_(io) {}
ControlServer::~ControlServer() { close(); }

void ControlServer::listen(const std::string& path, int mode, const std::string& group) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  if (fs::exists(fs::symlink_status(p))) {
    // A socket left by a killed daemon: refuse if another daemon still answers on it.
    stream_protocol::socket probe(io_);
    boost::system::error_code ec;
    probe.connect(stream_protocol::endpoint(path), ec);
    if (!ec) throw std::runtime_error("control socket " + path + ": another rigd is already serving it");
    if (!fs::is_socket(fs::symlink_status(p)))
      throw std::runtime_error("control socket " + path + ": exists and is not a socket; move it aside");
    fs::remove(p);
  }
  acceptor_ = std::make_unique<stream_protocol::acceptor>(io_);
  boost::system::error_code ec;
  acceptor_->open(stream_protocol(), ec);
  if (!ec) acceptor_->bind(stream_protocol::endpoint(path), ec);
  if (!ec) acceptor_->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("control socket " + path + ": " + ec.message());
  path_ = path;
  if (!group.empty()) {
    struct group* g = getgrnam(group.c_str());
    if (!g) throw std::runtime_error("control socket: [control] socket_group '" + group + "' does not exist");
    if (chown(path.c_str(), static_cast<uid_t>(-1), g->gr_gid) != 0)
      throw std::runtime_error("control socket " + path + ": cannot give it to group '" + group + "'");
  }
  if (chmod(path.c_str(), static_cast<mode_t>(mode)) != 0)
    throw std::runtime_error("control socket " + path + ": cannot set its mode");
  spdlog::info("control socket {} (mode {:o}{})", path, mode, group.empty() ? "" : ", group " + group);
  accept();
}

void ControlServer::accept() {
  if (!acceptor_) return;
  acceptor_->async_accept([this](boost::system::error_code ec, stream_protocol::socket sock) {
    if (ec == asio::error::operation_aborted || !acceptor_) return;  // close()
    if (ec) {
      accept_failed(ec);
      return;
    }
    if (accept_failing_) spdlog::info("control socket: accepting clients again");
    accept_failing_ = false;
    admit(std::move(sock));
    accept();
  });
}

// Out of descriptors (EMFILE, ENFILE) or buffers, the pending connection stays in the
// listen backlog and the socket stays readable: accepting again at once would spin, never
// accepting again would leave rigd without a control socket until restarted. So: pause,
// then accept again; one warning per burst.
void ControlServer::accept_failed(const boost::system::error_code& ec) {
  if (!accept_failing_)
    spdlog::warn("control socket accept: {} (retrying every {} ms)", ec.message(), limits_.accept_retry.count());
  accept_failing_ = true;
  accept_retry_timer_.expires_after(limits_.accept_retry);
  accept_retry_timer_.async_wait([this](boost::system::error_code wec) {
    if (!wec) accept();
  });
}

// Every newcomer gets in, so that `rig abort` and `rig stand stop` always do (header: the
// policy). Over the cap the longest-idle non-subscriber is closed for it; with every slot
// a subscriber it takes a reserved slot (the oldest reserved one closed if none is free).
void ControlServer::admit(stream_protocol::socket sock) {
  const bool full = sessions_.size() - reserved_.size() >= limits_.max_clients;
  bool reserved = false;
  if (full) {
    if (!over_cap_)
      spdlog::warn("control socket: {} clients connected (the maximum): the longest idle ones make room for new "
                   "ones", limits_.max_clients);
    over_cap_ = true;
    if (!evict_longest_idle(false)) {
      reserved = true;
      if (reserved_.size() >= limits_.max_reserved) evict_longest_idle(true);
    }
  } else {
    over_cap_ = false;
  }
  auto s = std::make_shared<ControlSession>(std::move(sock), *this, reserved);
  sessions_.insert(s);
  if (reserved) reserved_.insert(s);
  s->start();
}

// reserved = false: among the clients in a normal slot that do not subscribe; true: among
// the reserved ones. Returns whether one was closed.
bool ControlServer::evict_longest_idle(bool reserved) {
  std::shared_ptr<ControlSession> oldest;
  for (const auto& s : reserved ? reserved_ : sessions_) {
    if (!reserved && (s->subscriber() || s->reserved())) continue;
    if (!oldest || s->last_activity() < oldest->last_activity()) oldest = s;
  }
  if (!oldest) return false;
  spdlog::debug("control client uid {}: the longest idle{}: closed to make room", oldest->peer_uid(),
                reserved ? " on the reserved path" : "");
  oldest->close();
  return true;
}

void ControlServer::close() {
  accept_retry_timer_.cancel();
  if (acceptor_) {
    boost::system::error_code ec;
    acceptor_->close(ec);
    acceptor_.reset();
    std::error_code fec;
    std::filesystem::remove(path_, fec);
  }
  auto all = sessions_;
  for (auto& s : all) s->close();
  sessions_.clear();
  subscribers_.clear();
  reserved_.clear();
}

void ControlServer::broadcast(const std::string& line) {
  // A copy: send() may drop a subscriber that is not reading (close() -> forget() erases
  // it from subscribers_), and the copy's shared_ptrs keep every session alive until the
  // loop is done.
  const auto subscribers = subscribers_;
  for (const auto& s : subscribers) s->send(line);
}
std::size_t ControlServer::subscriber_count() const { return subscribers_.size(); }

void ControlServer::subscribe(const std::shared_ptr<ControlSession>& s) { subscribers_.insert(s); }

void ControlServer::forget(ControlSession* s) {
  for (auto it = sessions_.begin(); it != sessions_.end(); ++it)
    if (it->get() == s) {
      subscribers_.erase(*it);
      reserved_.erase(*it);
      sessions_.erase(it);
      return;
    }
}

ControlSession::ControlSession(stream_protocol::socket sock, ControlServer& server, bool reserved)
    : sock_(std::move(sock)), server_(server), idle_timer_(sock_.get_executor()), reserved_(reserved),
      buf_(control::kMaxMessageBytes + 1) {}

void ControlSession::start() {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (getsockopt(sock_.native_handle(), SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
    uid_ = static_cast<int>(cred.uid);
    spdlog::debug("control client pid {} uid {} gid {}", cred.pid, cred.uid, cred.gid);
  }
  last_activity_ = std::chrono::steady_clock::now();
  arm_idle_timer();
  read();
}

// Idle: nothing read from the client and nothing written to it for idle_timeout. A
// subscriber with no events queued is waiting, not idle; one whose queued events do not
// move is. A reserved client has reserved_deadline for its one request.
void ControlSession::arm_idle_timer() {
  const auto idle = reserved_ ? server_.limits().reserved_deadline : server_.limits().idle_timeout;
  if (idle.count() <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  idle_timer_.expires_at(std::max(last_activity_ + idle, now + std::chrono::milliseconds(1)));
  auto self = shared_from_this();
  idle_timer_.async_wait([this, self, idle](boost::system::error_code ec) {
    if (ec || closed_) return;
    const bool waiting_for_events = subscriber_ && out_.empty();
    if (waiting_for_events) last_activity_ = std::chrono::steady_clock::now();
    if (!waiting_for_events && std::chrono::steady_clock::now() - last_activity_ >= idle) {
      spdlog::info("control client uid {}: idle for {} ms: closed", uid_, idle.count());
      close();
      return;
    }
    arm_idle_timer();
  });
}

void ControlSession::read() {
  auto self = shared_from_this();
  asio::async_read_until(sock_, buf_, '\n', [this, self](boost::system::error_code ec, std::size_t n) {
    if (closed_) return;
    if (ec == asio::error::not_found) {  // the streambuf's max size: message too long
      send(R"({"ok":false,"error":"message over )" + std::to_string(control::kMaxMessageBytes) + R"( bytes"})");
      closed_after_write_ = true;
      return;
    }
    if (ec) {
      close();
      return;
    }
    last_activity_ = std::chrono::steady_clock::now();
    std::string line(asio::buffers_begin(buf_.data()), asio::buffers_begin(buf_.data()) + static_cast<long>(n) - 1);
    buf_.consume(n);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    answer(line);
    if (reserved_) {
      closed_after_write_ = true;  // one request on the reserved path
      if (!writing_) close();
      return;
    }
    read();
  });
}

namespace {
bool stop_class(const control::Request& r) {
  if (std::holds_alternative<control::AbortRequest>(r)) return true;
  const auto* st = std::get_if<control::StandRequest>(&r);
  return st && st->action == control::StandRequest::Action::stop;
}
}  // namespace

// Nothing a client sends may take the daemon down: an exception out of this handler
// would leave io_context::run() and end rigd mid-trial. Replies are dumped with invalid
// UTF-8 replaced (a port path or a message from the system may carry any byte).
void ControlSession::answer(const std::string& line) {
  auto error = [this](const std::string& why) {
    nlohmann::json j{{"ok", false}, {"error", why}};
    send(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  };
  try {
    auto req = control::parse_request(line);
    if (!req) return error(req.error().message);
    if (reserved_ && !stop_class(*req))
      return error("too many control clients (at most " + std::to_string(server_.limits().max_clients) +
                   "): only abort and stand stop are served now; try again later");
    if (std::holds_alternative<control::SubscribeRequest>(*req)) {
      subscriber_ = true;
      server_.subscribe(shared_from_this());
    }
    send(server_.handle(*req, *this));
  } catch (const std::exception& e) {
    spdlog::error("control client uid {}: request failed: {}", uid_, e.what());
    error(std::string("internal error: ") + e.what());
  }
}

void ControlSession::send(const std::string& line) {
  if (closed_) return;
  if (out_.size() >= server_.limits().max_queued_events) {
    spdlog::warn("control client uid {} is not reading its events: dropped", uid_);
    close();
    return;
  }
  out_.push_back(line + "\n");
  if (!writing_) write_next();
}

void ControlSession::write_next() {
  if (out_.empty() || closed_) {
    writing_ = false;
    if (closed_after_write_) close();
    return;
  }
  writing_ = true;
  auto self = shared_from_this();
  asio::async_write(sock_, asio::buffer(out_.front()), [this, self](boost::system::error_code ec, std::size_t) {
    if (ec) {
      close();
      return;
    }
    last_activity_ = std::chrono::steady_clock::now();
    out_.pop_front();
    write_next();
  });
}

void ControlSession::close() {
  if (closed_) return;
  closed_ = true;
  boost::system::error_code ec;
  sock_.shutdown(stream_protocol::socket::shutdown_both, ec);
  sock_.close(ec);
  idle_timer_.cancel();
  // forget() drops the server's references; the last one is released after this
  // function returns (posted), never while the session is inside its own member function.
  auto self = shared_from_this();
  server_.forget(this);
  asio::post(sock_.get_executor(), [self] {});
}

}  // namespace rig::rigd
