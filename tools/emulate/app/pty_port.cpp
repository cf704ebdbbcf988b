#include "pty_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace rig::emulate {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::system_error(errno, std::generic_category(), what); }
}  // namespace

PtyPort::PtyPort(std::string name, std::string link) : name_(std::move(name)), link_(std::move(link)) {}

PtyPort::~PtyPort() { unplug(); }

void PtyPort::plug() {
  if (plugged()) return;
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0) fail(name_ + ": posix_openpt");
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0) {
    ::close(m);
    fail(name_ + ": grantpt/unlockpt");
  }
  char buf[128];
  if (::ptsname_r(m, buf, sizeof buf) != 0) {
    ::close(m);
    fail(name_ + ": ptsname");
  }
  // Raw mode on the slave (no echo, no line discipline, no CR/LF translation): the
  // bytes the instrument sends arrive unchanged. The setting lives with the pty, so
  // the slave can be closed again; while nobody has it open the master reports hangup,
  // which is how has_reader() knows to discard output.
  const int s = ::open(buf, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (s < 0) {
    ::close(m);
    fail(name_ + ": open " + buf);
  }
  termios tio{};
  ::tcgetattr(s, &tio);
  ::cfmakeraw(&tio);
  ::cfsetispeed(&tio, B9600);
  ::cfsetospeed(&tio, B9600);
  ::tcsetattr(s, TCSANOW, &tio);
  ::close(s);
  master_fd_ = m;
  slave_path_ = buf;
  make_link();
  spdlog::info("{}: plugged in as {}{}", name_, slave_path_, link_.empty() ? "" : " (link " + link_ + ")");
}

void PtyPort::unplug() {
  if (!plugged()) return;
  remove_link();
  ::close(master_fd_);
  master_fd_ = -1;
  spdlog::info("{}: unplugged ({})", name_, slave_path_);
}

void PtyPort::make_link() {
  if (link_.empty()) return;
  struct stat st{};
  if (::lstat(link_.c_str(), &st) == 0 && !S_ISLNK(st.st_mode))
    throw std::runtime_error(name_ + ": " + link_ + " exists and is not a symlink; refusing to replace it");
  // Atomic replacement: a client never sees the link missing or half made.
  const std::string tmp = link_ + ".tmp" + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0) fail(name_ + ": symlink " + tmp);
  if (::rename(tmp.c_str(), link_.c_str()) != 0) fail(name_ + ": rename to " + link_);
}

void PtyPort::remove_link() {
  if (link_.empty()) return;
  char target[256];
  const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
  if (n < 0) return;
  target[n] = '\0';
  if (slave_path_ == target) ::unlink(link_.c_str());  // only our own link
}

bool PtyPort::has_reader() const {
  if (!plugged()) return false;
  pollfd p{master_fd_, POLLOUT, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

std::size_t PtyPort::write(std::string_view bytes) {
  if (bytes.empty() || !has_reader()) return 0;
  const ssize_t n = ::write(master_fd_, bytes.data(), bytes.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

std::string PtyPort::read_available() {
  std::string out;
  if (!plugged()) return out;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(master_fd_, buf, sizeof buf);
    if (n <= 0) break;  // EAGAIN, or EIO while nobody has the slave open
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

int PtyPort::reader_baud() const {
  if (!plugged()) return 0;
  termios tio{};
  // On Linux the master's TCGETS reports the slave's termios: the reader's settings.
  if (::tcgetattr(master_fd_, &tio) != 0) return 0;
  switch (::cfgetospeed(&tio)) {
    case B1200: return 1200;
    case B2400: return 2400;
    case B4800: return 4800;
    case B9600: return 9600;
    case B19200: return 19200;
    case B38400: return 38400;
    case B57600: return 57600;
    case B115200: return 115200;
    default: return 0;
  }
}

}  // namespace rig::emulate
