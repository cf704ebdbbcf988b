#include "port_claim.hpp"

#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "rig/daq/errors.hpp"

namespace rig::daq::detail {
namespace {

// The pid holding a FLOCK on the device `st` names, from /proc/locks
// ("1: FLOCK  ADVISORY  WRITE 1234 00:1a:5 0 EOF"), or 0.
long lock_holder(const struct stat& st) {
  std::ifstream locks("/proc/locks");
  const std::string want = [&] {
    char b[64];
    std::snprintf(b, sizeof b, "%02x:%02x:%lu", major(st.st_dev), minor(st.st_dev), static_cast<unsigned long>(st.st_ino));
    return std::string(b);
  }();
  for (std::string line; std::getline(locks, line);) {
    std::istringstream in(line);
    std::string n, kind, mode, access, dev;
    long pid = 0;
    if (in >> n >> kind >> mode >> access >> pid >> dev && kind == "FLOCK" && dev == want) return pid;
  }
  return 0;
}

std::string command_line(long pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/cmdline");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (char& c : s)
    if (c == '\0') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// The refusal naming who holds the port; `st`: the device's stat, or null when unknown.
common::Error busy_error(const std::string& path, const struct stat* st) {
  std::string who = "another process";
  if (const long pid = st ? lock_holder(*st) : 0; pid > 0) who = "pid " + std::to_string(pid) + " (" + command_line(pid) + ")";
  return make_error(errc::port_busy, "serial port " + path + " is in use by " + who);
}

}  // namespace

common::Error port_busy(const std::string& path) {
  struct stat st{};
  return busy_error(path, ::stat(path.c_str(), &st) == 0 ? &st : nullptr);
}

common::Status claim_port(int fd, const std::string& path, bool exclusive_tty) {
  if (exclusive_tty) (void)::ioctl(fd, TIOCEXCL);  // best effort: the flock below is the rule
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return common::ok_status();
  const int e = errno;
  if (e != EWOULDBLOCK) return make_error(errc::open_failed, "cannot lock " + path + ": " + std::strerror(e));
  struct stat st{};
  return busy_error(path, ::fstat(fd, &st) == 0 ? &st : nullptr);
}

}  // namespace rig::daq::detail
