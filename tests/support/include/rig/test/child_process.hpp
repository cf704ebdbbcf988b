#pragma once
// A child process for the tests that run the real executables: spawned with its stdout on a pipe we read lines
// from (stderr goes to a log file), signalled and reaped. Always killed on destruction.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace rig::test {

class Child {
 public:
  Child(std::vector<std::string> argv, const std::string& stderr_log);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Next stdout line within timeout (nullopt on timeout or EOF).
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Reads lines until one starts with prefix; returns it.
  std::optional<std::string> wait_for_line(const std::string& prefix, std::chrono::milliseconds timeout);
  void signal(int sig);
  // Waits for exit; returns the exit status (or 128+signal), nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buf_;
  std::optional<int> status_;
};

}  // namespace rig::test
