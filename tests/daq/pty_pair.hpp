#pragma once
// A real pseudo-terminal pair for driver tests: the driver opens the slave path, the test
// plays the instrument on the master.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rig::daq::test {

class PtyPair {
 public:
  PtyPair() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
      throw std::runtime_error("posix_openpt failed");
    const char* s = ::ptsname(master_);
    if (!s) throw std::runtime_error("ptsname failed");
    slave_ = s;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~PtyPair() { close_master(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  const std::string& slave_path() const { return slave_; }
  int master() const { return master_; }
  void close_master() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }

  void write(const std::string& bytes) const {
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + off, bytes.size() - off);
      if (n > 0) off += static_cast<std::size_t>(n);
      else {
        pollfd p{master_, POLLOUT, 0};
        ::poll(&p, 1, 100);
      }
    }
  }

  // Whatever the driver has written so far (waits up to `wait` for the first byte).
  std::string read_available(std::chrono::milliseconds wait = std::chrono::milliseconds(0)) const {
    std::string out;
    pollfd p{master_, POLLIN, 0};
    if (wait.count() > 0) ::poll(&p, 1, static_cast<int>(wait.count()));
    char buf[512];
    for (;;) {
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  int master_ = -1;
  std::string slave_;
};

// Runs the io_context in small slices until `pred()` or the deadline; `between()` runs
// after each slice (the test's instrument side).
template <class Pred, class Between>
bool run_until(boost::asio::io_context& io, Pred pred, Between between,
               std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred() && std::chrono::steady_clock::now() < end) {
    io.run_for(std::chrono::milliseconds(2));
    if (io.stopped()) io.restart();
    between();
  }
  return pred();
}
template <class Pred>
bool run_until(boost::asio::io_context& io, Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
  return run_until(io, pred, [] {}, timeout);
}

}  // namespace rig::daq::test
