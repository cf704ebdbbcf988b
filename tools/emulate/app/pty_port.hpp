#pragma once
// One emulated serial port: a pseudo-terminal master the emulator plays the instrument
// on, its slave (what the daemon opens, set to raw mode) and an optional stable symlink
// to the slave. Unplugging closes the master - a reader of the slave sees hangup (poll
// POLLHUP, read 0/EIO, write EIO) like a USB adapter pulled out - and removes the link;
// replugging creates a new pty and points the link at it.
#include <string>
#include <string_view>

namespace rig::emulate {

class PtyPort {
 public:
  PtyPort(std::string name, std::string link);
  ~PtyPort();
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;

  // Throws std::system_error naming the port on failure.
  void plug();
  void unplug();
  bool plugged() const { return master_fd_ >= 0; }

  int fd() const { return master_fd_; }
  const std::string& name() const { return name_; }
  const std::string& slave_path() const { return slave_path_; }
  const std::string& link() const { return link_; }
  // What a client should open: the link if there is one, else the pty.
  const std::string& client_path() const { return link_.empty() ? slave_path_ : link_; }

  // True while some process has the slave open (the master reports no hangup).
  bool has_reader() const;
  // Writes the bytes if a reader is there; a full buffer (reader not reading) loses
  // them like a UART nobody listens to. Returns the bytes actually written.
  std::size_t write(std::string_view bytes);
  // Whatever the reader has sent, "" if nothing.
  std::string read_available();
  // The output rate the reader set on the slave (termios, read through the master), in
  // baud; 0 when not plugged or not one of the standard rates.
  int reader_baud() const;

 private:
  void make_link();
  void remove_link();

  std::string name_;
  std::string link_;
  std::string slave_path_;
  int master_fd_ = -1;
};

}  // namespace rig::emulate
