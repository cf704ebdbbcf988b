#pragma once
// A blocking client for rigd's control socket (newline-delimited JSON).
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rig::cli {

class ControlClient {
 public:
  // Throws std::runtime_error naming the socket and what to do if rigd is not there.
  explicit ControlClient(const std::string& socket_path);
  ~ControlClient();
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;

  nlohmann::json request(const nlohmann::json& req);  // one request, its reply
  // The next line the daemon pushes (events after "subscribe"); nullopt on timeout, on
  // close, or as soon as wake_fd (if >= 0: a SignalPipe) is readable: the caller reads it.
  std::optional<nlohmann::json> next(int timeout_ms, int wake_fd = -1);
  bool closed() const { return closed_; }

 private:
  std::optional<std::string> read_line(int timeout_ms, int wake_fd = -1);
  int fd_ = -1;
  std::string buf_;
  std::deque<nlohmann::json> events_;  // pushed events that arrived before a reply
  bool closed_ = false;
  std::string path_;
};

}  // namespace rig::cli
