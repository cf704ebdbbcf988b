#pragma once
// The emulator's control socket: a Unix stream socket, one text command per line, one
// reply line per command (control_protocol.hpp). Non-blocking; polled by the event loop.
#include <functional>
#include <string>
#include <vector>

#include <poll.h>

namespace rig::emulate {

class ControlServer {
 public:
  using Handler = std::function<std::string(const std::string& line)>;
  // Throws std::system_error naming the path. A stale socket file is replaced.
  ControlServer(std::string path, Handler handler);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  const std::string& path() const { return path_; }
  // Adds the descriptors to poll; handle() then serves the ones that are ready.
  void add_pollfds(std::vector<pollfd>& fds) const;
  void handle(const std::vector<pollfd>& fds);

 private:
  struct Client {
    int fd;
    std::string in;
  };
  void accept_clients();
  bool serve(Client& c);  // false: close it

  std::string path_;
  Handler handler_;
  int listen_fd_ = -1;
  std::vector<Client> clients_;
};

}  // namespace rig::emulate
