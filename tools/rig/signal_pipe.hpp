#pragma once
// SIGINT, SIGTERM and SIGHUP caught into a self-pipe while a command follows a trial, so
// its wait loop (poll on the control socket and fd()) decides what to do: the handler
// only writes the signal number to the pipe. The previous handlers come back on
// destruction. One instance at a time (the handler writes to a process-wide descriptor).
#include <optional>

namespace rig::cli {

class SignalPipe {
 public:
  SignalPipe();
  ~SignalPipe();
  SignalPipe(const SignalPipe&) = delete;
  SignalPipe& operator=(const SignalPipe&) = delete;

  int fd() const { return read_fd_; }  // readable when a signal is pending
  // The first pending signal (the rest of the queue is drained), nullopt if none.
  std::optional<int> take();

 private:
  int read_fd_ = -1;
};

// "Ctrl-C", "SIGTERM", "SIGHUP (terminal closed)": what the technician did, for messages.
const char* signal_description(int sig);

}  // namespace rig::cli
