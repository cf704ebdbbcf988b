#pragma once
// The part of a serial driver that is the same for the indicator and the stand: opening
// the port onto the io_context, the read loop, writing a buffer, closing. A generation
// number, bumped by open() and close(), guards every handler: a read or write that
// completes for a port since closed (or closed and reopened) does nothing. The driver
// gets bytes stamped with the time of the read that brought them, and I/O errors as the
// driver's fault (already mapped by detail::io_fault); it keeps its own framer, queue and
// timers, and its own close sequence around close().
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "rig/common/result.hpp"
#include "rig/daq/ci600_frame.hpp"  // Bytes
#include "rig/daq/serial_port.hpp"

namespace rig::daq::detail {

class PortLink {
 public:
  // `bytes` gets what one read brought, with the monotonic and wall-clock time of that read
  // (the last byte of every frame it completes arrived then). `io_error` gets a read or
  // write failure other than a cancellation.
  struct Handlers {
    std::function<void(Bytes bytes, std::int64_t mono_ns, std::int64_t wall_ns)> bytes;
    std::function<void(const common::Error&)> io_error;
  };

  // `device` names the instrument in messages ("indicator", "stand").
  PortLink(boost::asio::io_context& io, std::string device, SerialSettings serial, Handlers handlers);

  // Opens and configures the port and starts reading. `owner` keeps the driver alive while
  // a read is outstanding (the handlers call into it). Errors name the port.
  common::Status open(std::shared_ptr<void> owner);
  // Cancels the outstanding read/write and closes the descriptor; no handler of the old
  // port runs afterwards.
  void close();
  bool is_open() const { return sd_.has_value(); }

  // Writes all of `buf` (which must live until `done` runs). `done(true)` after the write,
  // `done(false)` if it failed or was cancelled (a failure also goes to io_error, after
  // done). Nothing runs if the port was closed in between.
  void write(const std::string& buf, std::shared_ptr<void> owner, std::function<void(bool ok)> done);

  // Bumped by open() and close(): a driver's timers compare it as the reads do.
  std::uint64_t generation() const { return gen_; }
  int native_handle() { return sd_->native_handle(); }
  // The device path opened, else the configured port.
  const std::string& name() const { return path_.empty() ? serial_.port : path_; }

 private:
  void start_read(std::shared_ptr<void> owner);
  void on_read(std::uint64_t g, const boost::system::error_code& ec, std::size_t n, std::shared_ptr<void> owner);

  boost::asio::io_context& io_;
  std::string device_;
  Handlers handlers_;
  std::optional<boost::asio::posix::stream_descriptor> sd_;
  SerialSettings serial_;
  std::string path_;
  std::array<std::uint8_t, 1024> rbuf_{};
  std::uint64_t gen_ = 0;
};

}  // namespace rig::daq::detail
