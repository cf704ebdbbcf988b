#pragma once
// The part of a serial driver that is the same for the indicator and the stand: opening
// the port onto the io_context, the read loop, writing a buffer, closing. The read loop
// waits for the port to become readable and reads what is there; a driver may ask it to
// hold off for a while before the next read instead (the indicator, to read its stream in
// batches: one wake-up for several frames). A generation
// number, bumped by open() and close(), guards every handler: a read or write that
// completes for a port since closed (or closed and reopened) does nothing. The driver
// gets bytes stamped with the time of the read that brought them, and I/O errors as the
// driver's fault (already mapped by detail::io_fault); it keeps its own framer, queue and
// timers, and its own close sequence around close().
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <array>
#include <chrono>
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
  struct ReadInfo {
    std::int64_t mono_ns = 0;     // when the read returned
    std::int64_t wall_ns = 0;
    std::int64_t drained_mono_ns = 0;  // when a read last left the port empty (0: not yet)
    // The read returned as soon as data arrived on an empty port, so its last byte arrived
    // at mono_ns (give or take the host's wake-up); else it collected what came in a hold.
    bool prompt = true;
  };
  enum class Next { on_data, after_hold };
  // `bytes` gets what one read brought and says how to read next: when data arrives, or
  // after the hold (if one is set). `io_error` gets a read or write failure other than a
  // cancellation.
  struct Handlers {
    std::function<Next(Bytes bytes, const ReadInfo& read)> bytes;
    std::function<void(const common::Error&)> io_error;
  };

  // `device` names the instrument in messages ("indicator", "stand"). `hold`: how long
  // Next::after_hold waits before reading (0: it reads on data, as Next::on_data).
  PortLink(boost::asio::io_context& io, std::string device, SerialSettings serial, Handlers handlers,
           std::chrono::milliseconds hold = std::chrono::milliseconds(0));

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
  int native_handle() { return held_fd_ >= 0 ? held_fd_ : sd_->native_handle(); }
  // The device path opened, else the configured port.
  const std::string& name() const { return path_.empty() ? serial_.port : path_; }

 private:
  void wait_for_data(std::shared_ptr<void> owner);
  void read_now(bool prompt, std::shared_ptr<void> owner);
  void hold(std::shared_ptr<void> owner);
  boost::system::error_code reregister();

  boost::asio::io_context& io_;
  std::string device_;
  Handlers handlers_;
  std::optional<boost::asio::posix::stream_descriptor> sd_;
  SerialSettings serial_;
  std::string path_;
  std::array<std::uint8_t, 1024> rbuf_{};
  std::uint64_t gen_ = 0;
  std::chrono::milliseconds hold_;
  boost::asio::steady_timer hold_timer_;
  std::int64_t drained_mono_ns_ = 0;
  int held_fd_ = -1;  // the descriptor, out of the reactor during a hold
  int writes_in_flight_ = 0;
};

}  // namespace rig::daq::detail
