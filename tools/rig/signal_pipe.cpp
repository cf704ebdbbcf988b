#include "signal_pipe.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rig::cli {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
int g_write_fd = -1;
struct sigaction g_previous[3];

// Async-signal-safe: one write(2) of one byte, errno preserved.
extern "C" void on_signal(int sig) {
  const int saved = errno;
  const unsigned char b = static_cast<unsigned char>(sig);
  if (g_write_fd >= 0) {
    const ssize_t n = ::write(g_write_fd, &b, 1);  // a full pipe: a signal is pending already
    (void)n;
  }
  errno = saved;
}

}  // namespace

SignalPipe::SignalPipe() {
  if (g_write_fd >= 0) throw std::logic_error("SignalPipe: one at a time");
  int p[2];
  if (::pipe2(p, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2: " + std::string(std::strerror(errno)));
  read_fd_ = p[0];
  g_write_fd = p[1];
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // the wait loop polls the pipe; other calls carry on
  for (std::size_t i = 0; i < 3; ++i) ::sigaction(kSignals[i], &sa, &g_previous[i]);
}

SignalPipe::~SignalPipe() {
  for (std::size_t i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  ::close(g_write_fd);
  g_write_fd = -1;
  ::close(read_fd_);
}

std::optional<int> SignalPipe::take() {
  std::optional<int> first;
  unsigned char b[16];
  ssize_t n;
  while ((n = ::read(read_fd_, b, sizeof b)) > 0)
    if (!first) first = b[0];
  return first;
}

const char* signal_description(int sig) {
  switch (sig) {
    case SIGINT: return "Ctrl-C";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP (terminal closed)";
    default: return "a signal";
  }
}

}  // namespace rig::cli
