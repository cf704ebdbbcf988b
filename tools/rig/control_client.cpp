#include "control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rig::cli {

ControlClient::ControlClient(const std::string& path) : path_(path) {
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("socket(): " + std::string(std::strerror(errno)));
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) throw std::runtime_error("control socket path too long: " + path);
  std::strcpy(addr.sun_path, path.c_str());
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    int e = errno;
    ::close(fd_);
    fd_ = -1;
    std::string hint = e == EACCES ? " (you are not allowed to control the rig: ask to be added to the socket's group)"
                                   : " (is rigd running? start it, or pass --socket / --config)";
    throw std::runtime_error("cannot connect to rigd at " + path + ": " + std::strerror(e) + hint);
  }
}

ControlClient::~ControlClient() {
  if (fd_ >= 0) ::close(fd_);
}

nlohmann::json ControlClient::request(const nlohmann::json& req) {
  std::string line = req.dump() + "\n";
  std::size_t off = 0;
  while (off < line.size()) {
    ssize_t n = ::send(fd_, line.data() + off, line.size() - off, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("rigd at " + path_ + ": " + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
  // Events pushed before the reply (replies carry "ok") are kept for next().
  for (;;) {
    auto l = read_line(10000);
    if (!l) throw std::runtime_error("rigd at " + path_ + " did not answer");
    auto j = nlohmann::json::parse(*l, nullptr, false);
    if (j.is_object() && j.contains("ok")) return j;
    if (j.is_object()) events_.push_back(std::move(j));
  }
}

std::optional<nlohmann::json> ControlClient::next(int timeout_ms, int wake_fd) {
  if (!events_.empty()) {
    auto j = std::move(events_.front());
    events_.pop_front();
    return j;
  }
  auto l = read_line(timeout_ms, wake_fd);
  if (!l) return std::nullopt;
  auto j = nlohmann::json::parse(*l, nullptr, false);
  if (j.is_discarded()) return nlohmann::json::object();
  return j;
}

std::optional<std::string> ControlClient::read_line(int timeout_ms, int wake_fd) {
  for (;;) {
    if (auto p = buf_.find('\n'); p != std::string::npos) {
      std::string l = buf_.substr(0, p);
      buf_.erase(0, p + 1);
      return l;
    }
    if (closed_) return std::nullopt;
    pollfd pfd[2] = {{fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
    int r = ::poll(pfd, wake_fd >= 0 ? 2 : 1, timeout_ms);
    if (r == 0) return std::nullopt;
    if (r < 0) {
      if (errno == EINTR) continue;
      return std::nullopt;
    }
    if (wake_fd >= 0 && (pfd[1].revents & POLLIN)) return std::nullopt;
    char tmp[4096];
    ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n <= 0) {
      closed_ = true;
      continue;
    }
    buf_.append(tmp, static_cast<std::size_t>(n));
  }
}

}  // namespace rig::cli
