#pragma once
// Test harness for the real rig-emulate executable: spawns it, waits for its READY line,
// opens its ports with plain POSIX termios (nothing from rig::daq), talks to its control
// socket. Everything has a timeout so a broken emulator fails a test instead of hanging it.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rig/test/temp_dir.hpp"

namespace emu_test {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A running rig-emulate with its links and control socket in a private temp dir.
class EmulatorProcess {
 public:
  explicit EmulatorProcess(std::vector<std::string> extra_args, bool wait_ready = true) {
    indicator_link = dir_ / "indicator";
    stand_link = dir_ / "stand";
    control = dir_ / "control.sock";
    std::vector<std::string> args{RIG_EMULATE_EXE, "--indicator-link", indicator_link, "--stand-link", stand_link,
                                  "--control", control, "--log-level", "warn"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      const int err = ::open((dir_ / "stderr.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) ::dup2(err, 2);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    stdout_fd_ = out[0];
    if (wait_ready) read_ready();
  }
  ~EmulatorProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      if (!wait_exit(3.0)) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
      }
    }
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
  }

  // Reads stdout until the READY line; returns all lines read.
  std::vector<std::string> read_ready(double timeout_s = 5.0) {
    const auto t0 = Clock::now();
    while (seconds_since(t0) < timeout_s) {
      std::string line = read_stdout_line(timeout_s - seconds_since(t0));
      if (line.empty()) break;
      lines.push_back(line);
      if (line.rfind("READY ", 0) == 0) {
        std::istringstream in(line.substr(6));
        for (std::string kv; in >> kv;) {
          const auto eq = kv.find('=');
          if (eq != std::string::npos) ready[kv.substr(0, eq)] = kv.substr(eq + 1);
        }
        return lines;
      }
    }
    throw std::runtime_error("rig-emulate printed no READY line; stderr: " + stderr_text());
  }

  // Exit status once it has exited (true), or false after the timeout.
  bool wait_exit(double timeout_s) {
    const auto t0 = Clock::now();
    while (seconds_since(t0) < timeout_s) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_status = status;
        pid_ = -1;
        return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  void terminate() { ::kill(pid_, SIGTERM); }
  std::string stderr_text() const {
    std::ifstream f(dir_ / "stderr.log");
    return std::string(std::istreambuf_iterator<char>(f), {});
  }

  std::string indicator_link, stand_link, control;
  std::vector<std::string> lines;
  std::map<std::string, std::string> ready;
  int exit_status = -1;

 private:
  std::string read_stdout_line(double timeout_s) {
    std::string line;
    const auto t0 = Clock::now();
    while (seconds_since(t0) < timeout_s) {
      pollfd p{stdout_fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char c;
      if (::read(stdout_fd_, &c, 1) != 1) return line;
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }
  rig::test::TempDir dir_{"rig-emu-test"};
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
};

// A serial client on a pty slave, configured with termios like any serial program.
class Serial {
 public:
  explicit Serial(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("open " + path + ": " + std::strerror(errno));
    termios t{};
    ::tcgetattr(fd_, &t);
    ::cfmakeraw(&t);
    ::cfsetspeed(&t, B9600);
    ::tcsetattr(fd_, TCSANOW, &t);
    ::tcflush(fd_, TCIOFLUSH);
  }
  ~Serial() {
    if (fd_ >= 0) ::close(fd_);
  }
  Serial(const Serial&) = delete;
  Serial& operator=(const Serial&) = delete;

  int fd() const { return fd_; }
  void write(const std::string& s) {
    if (::write(fd_, s.data(), s.size()) != static_cast<ssize_t>(s.size())) throw std::runtime_error("serial write");
  }
  // Everything that arrives within `seconds`.
  std::string read_for(double seconds) {
    std::string out;
    const auto t0 = Clock::now();
    for (double left = seconds; left > 0; left = seconds - seconds_since(t0)) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
      if (p.revents & (POLLHUP | POLLERR)) break;
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // Reads until `terminator` has arrived (or the timeout); returns what came.
  std::string read_until(const std::string& terminator, double timeout_s = 1.0) {
    std::string out;
    const auto t0 = Clock::now();
    while (out.find(terminator) == std::string::npos && seconds_since(t0) < timeout_s) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      if (p.revents & (POLLHUP | POLLERR)) break;
      char c;
      if (::read(fd_, &c, 1) == 1) out += c;
    }
    return out;
  }
  std::string ask(const std::string& cmd, double timeout_s = 1.0) {
    write(cmd);
    return read_until("\r\n", timeout_s);
  }

 private:
  int fd_ = -1;
};

// One line out, one line back.
inline std::string control_request(const std::string& socket_path, const std::string& line) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket_path.c_str(), sizeof addr.sun_path - 1);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    throw std::runtime_error("connect " + socket_path);
  }
  const std::string msg = line + "\n";
  (void)::write(fd, msg.data(), msg.size());
  std::string reply;
  const auto t0 = Clock::now();
  while (seconds_since(t0) < 2.0) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char c;
    if (::read(fd, &c, 1) != 1 || c == '\n') break;
    reply += c;
  }
  ::close(fd);
  return reply;
}

// Splits a byte stream into the CAS 22-byte frames it holds, sliding one byte at a time
// over anything that is not one (independent of the emulator's own encoder).
inline bool looks_like_cas22(const std::string& s, std::size_t i) {
  if (i + 22 > s.size()) return false;
  const std::string st = s.substr(i, 2), gs = s.substr(i + 3, 2);
  return (st == "ST" || st == "US" || st == "OL") && s[i + 2] == ',' && (gs == "GS" || gs == "NT") &&
         s[i + 5] == ',' && (static_cast<unsigned char>(s[i + 7]) & 0x80) && s[i + 8] == ',' && s[i + 17] == ' ' &&
         s[i + 20] == '\r' && s[i + 21] == '\n';
}
inline std::vector<std::string> cas22_frames(const std::string& s, std::size_t* junk_bytes = nullptr) {
  std::vector<std::string> frames;
  std::size_t junk = 0;
  for (std::size_t i = 0; i < s.size();) {
    if (looks_like_cas22(s, i)) {
      frames.push_back(s.substr(i, 22));
      i += 22;
    } else {
      ++junk;
      ++i;
    }
  }
  if (junk_bytes) *junk_bytes = junk;
  return frames;
}
// The weight in kg of a frame's 8-character field (spaces or zeros, optional '-').
inline double weight_of(const std::string& field) { return std::stod(field); }

}  // namespace emu_test
