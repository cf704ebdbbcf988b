#pragma once
// The reliability suites' HTTP client for rigd's browser view ([web] on a loopback port):
// one request per connection, as a browser's fetch() of the page's Abort or a download,
// and the port rigd chose for listen = "127.0.0.1:0" (read from its log).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "rig/test/files.hpp"

namespace rig::reliability {

// The port of rigd's "web: http://127.0.0.1:PORT/" log line; 0 if none within 10 s.
inline int web_port(const std::filesystem::path& rigd_log) {
  const std::string mark = "web: http://127.0.0.1:";
  for (int i = 0; i < 200; ++i) {
    const std::string log = test::read_file(rigd_log);
    if (const auto at = log.find(mark); at != std::string::npos) return std::stoi(log.substr(at + mark.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

// A connected loopback TCP socket (-1 on failure).
inline int tcp_connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return fd;
  if (fd >= 0) ::close(fd);
  return -1;
}

// One request (Connection: close); the whole reply, "" if the connection failed.
inline std::string http_request(int port, const std::string& method, const std::string& target,
                                const std::string& token = "", const std::string& body = "") {
  const int fd = tcp_connect(port);
  if (fd < 0) return "";
  timeval tv{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string req = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                    "\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\n";
  if (!token.empty()) req += "Authorization: Bearer " + token + "\r\n";
  req += "\r\n" + body;
  std::string out;
  if (::write(fd, req.data(), req.size()) == static_cast<ssize_t>(req.size())) {
    char buf[4096];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

// "HTTP/1.1 200 OK..." -> 200; 0 if no status line.
inline int http_status(const std::string& reply) {
  return reply.rfind("HTTP/1.1 ", 0) == 0 && reply.size() >= 12 ? std::stoi(reply.substr(9, 3)) : 0;
}
// The body after the header.
inline std::string http_body(const std::string& reply) {
  const auto at = reply.find("\r\n\r\n");
  return at == std::string::npos ? "" : reply.substr(at + 4);
}

}  // namespace rig::reliability
