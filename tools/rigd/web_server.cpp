#include "web_server.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "web_session.hpp"

namespace rig::rigd {

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::local::stream_protocol;

WebServer::WebServer(asio::io_context& io, WebApi api, control::WebAccess access, WebLimits limits)
    : io_(io), api_(std::move(api)), access_(std::move(access)), limits_(limits) {}
WebServer::~WebServer() { close(); }

void WebServer::listen_tcp(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error("web: listen '" + host_port + "' is not HOST:PORT");
  boost::system::error_code ec;
  const auto addr = asio::ip::make_address(host_port.substr(0, colon), ec);
  if (ec) throw std::runtime_error("web: listen '" + host_port + "': not an IP address");
  const int port = std::stoi(host_port.substr(colon + 1));
  tcp_ = std::make_unique<tcp::acceptor>(io_);
  const tcp::endpoint ep(addr, static_cast<std::uint16_t>(port));
  tcp_->open(ep.protocol(), ec);
  if (!ec) tcp_->set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) tcp_->bind(ep, ec);
  if (!ec) tcp_->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("web: listen " + host_port + ": " + ec.message());
  listen_host_ = addr.to_string();
  spdlog::info("web: http://{}:{}/", addr.to_string(), tcp_port());
  accept_tcp();
}

void WebServer::listen_unix(const std::string& path) {
  std::error_code fec;
  if (std::filesystem::is_socket(std::filesystem::symlink_status(path, fec))) std::filesystem::remove(path, fec);
  unix_ = std::make_unique<stream_protocol::acceptor>(io_);
  boost::system::error_code ec;
  unix_->open(stream_protocol(), ec);
  if (!ec) unix_->bind(stream_protocol::endpoint(path), ec);
  if (!ec) unix_->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("web: unix socket " + path + ": " + ec.message());
  unix_path_ = path;
  spdlog::info("web: unix socket {} (for a reverse proxy; control allowed through it{})", path,
               access_.proxy_user_header.empty() ? "" : ", as the user in " + access_.proxy_user_header);
  accept_unix();
}

bool WebServer::host_allowed(std::string_view host) const {
  return control::host_allowed(host, listen_host_, access_.allowed_hosts);
}

std::uint16_t WebServer::tcp_port() const {
  boost::system::error_code ec;
  return tcp_ ? tcp_->local_endpoint(ec).port() : 0;
}

// Every newcomer gets in (header: the policy): over the cap the longest-idle connection
// is closed for it, or it takes a reserved slot (the oldest reserved one closed if none is
// free). Closed connections leave the set when their handlers end: not counted meanwhile.
bool WebServer::admit() {
  std::size_t normal = 0, reserved = 0;
  for (const auto* c : connections_->all)
    if (c->open()) ++(c->reserved() ? reserved : normal);
  if (normal < limits_.max_connections) {
    over_cap_ = false;
    return false;
  }
  if (!over_cap_)
    spdlog::warn("web: {} connections (the maximum): the longest idle ones make room for new ones",
                 limits_.max_connections);
  over_cap_ = true;
  if (evict_longest_idle(false)) return false;
  if (reserved >= limits_.max_reserved) evict_longest_idle(true);
  return true;
}

bool WebServer::evict_longest_idle(bool reserved) {
  WebConnection* oldest = nullptr;
  std::chrono::steady_clock::time_point oldest_since{};
  for (auto* c : connections_->all) {
    if (!c->open() || c->reserved() != reserved) continue;
    const auto since = c->idle_since();
    if (!since) continue;
    if (!oldest || *since < oldest_since) {
      oldest = c;
      oldest_since = *since;
    }
  }
  if (!oldest) return false;
  spdlog::debug("web: the longest idle connection{} closed to make room", reserved ? " on the reserved path" : "");
  oldest->evict();
  return true;
}

void WebServer::accept_tcp() {
  tcp_->async_accept([this](boost::system::error_code ec, tcp::socket sock) {
    if (!tcp_ || ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<web::HttpSession<tcp::socket>>(std::move(sock), *this, false, admit())->start();
    accept_tcp();
  });
}

void WebServer::accept_unix() {
  unix_->async_accept([this](boost::system::error_code ec, stream_protocol::socket sock) {
    if (!unix_ || ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<web::HttpSession<stream_protocol::socket>>(std::move(sock), *this, true, admit())->start();
    accept_unix();
  });
}

void WebServer::broadcast(const std::string& message) {
  if (live_.empty()) return;
  const auto shared = std::make_shared<const std::string>(message);
  const auto clients = live_;  // send() may drop a client (forget_live)
  for (const auto& c : clients) c->send(shared);
}

void WebServer::forget_live(LiveClient* c) {
  for (auto it = live_.begin(); it != live_.end(); ++it)
    if (it->get() == c) {
      live_.erase(it);
      return;
    }
}

void WebServer::close() {
  boost::system::error_code ec;
  if (tcp_) tcp_->close(ec);
  tcp_.reset();
  if (unix_) {
    unix_->close(ec);
    unix_.reset();
    std::error_code fec;
    std::filesystem::remove(unix_path_, fec);
  }
  const auto clients = live_;
  for (const auto& c : clients) c->close();
  live_.clear();
}

}  // namespace rig::rigd
