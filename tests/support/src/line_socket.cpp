#include "rig/test/line_socket.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rig::test {

std::string unix_request(const std::string& path, const std::string& line) {
  int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    throw std::runtime_error("connect " + path + ": " + std::strerror(errno));
  }
  std::string l = line + "\n";
  (void)!::write(fd, l.data(), l.size());
  std::string out;
  char c;
  pollfd pfd{fd, POLLIN, 0};
  while (poll(&pfd, 1, 3000) > 0 && ::read(fd, &c, 1) == 1 && c != '\n') out += c;
  close(fd);
  return out;
}

}  // namespace rig::test
