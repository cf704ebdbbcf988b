#include "port_link.hpp"

#include <unistd.h>

#include <boost/asio/write.hpp>

#include "io_errors.hpp"
#include "rig/common/time.hpp"

namespace rig::daq::detail {

namespace asio = boost::asio;

PortLink::PortLink(asio::io_context& io, std::string device, SerialSettings serial, Handlers handlers,
                   std::chrono::milliseconds hold)
    : io_(io),
      device_(std::move(device)),
      handlers_(std::move(handlers)),
      serial_(std::move(serial)),
      hold_(hold),
      hold_timer_(io) {}

common::Status PortLink::open(std::shared_ptr<void> owner) {
  if (sd_) return common::ok_status();
  auto p = open_serial(serial_);
  if (!p) return p.error();
  path_ = p->path;
  boost::system::error_code ec;
  sd_.emplace(io_);
  sd_->assign(p->fd, ec);
  // The loop reads itself once the port is readable: a read must return EAGAIN, not block.
  if (!ec) sd_->non_blocking(true, ec);
  if (ec) {
    ::close(p->fd);
    sd_.reset();
    return make_error(errc::open_failed, device_ + " port " + path_ + ": " + ec.message());
  }
  ++gen_;
  drained_mono_ns_ = 0;
  writes_in_flight_ = 0;
  wait_for_data(std::move(owner));
  return common::ok_status();
}

void PortLink::close() {
  if (!sd_) return;
  ++gen_;
  boost::system::error_code ec;
  sd_->cancel(ec);
  sd_->close(ec);
  sd_.reset();
  hold_timer_.cancel();
  if (held_fd_ >= 0) ::close(held_fd_);
  held_fd_ = -1;
}

// Waiting for readability, not async_read_some: a read is made only when there is data
// (no speculative read that finds the port empty after every frame), and the read that
// follows a wake-up is known to be prompt. Asio's reactor is edge-triggered, so the loop
// only waits after a read has left the port empty (it returned fewer bytes than asked).
void PortLink::wait_for_data(std::shared_ptr<void> owner) {
  if (const auto ec = reregister()) {
    handlers_.io_error(io_fault(device_, name(), "read", ec));
    return;
  }
  sd_->async_wait(asio::posix::descriptor_base::wait_read,
                  [this, g = gen_, owner](const boost::system::error_code& ec) mutable {
                    if (g != gen_ || !sd_) return;
                    if (ec) {
                      if (ec != asio::error::operation_aborted) handlers_.io_error(io_fault(device_, name(), "read", ec));
                      return;
                    }
                    read_now(true, std::move(owner));
                  });
}

// Back from a hold: the descriptor into the reactor again (nothing to do outside a hold).
boost::system::error_code PortLink::reregister() {
  boost::system::error_code ec;
  if (held_fd_ < 0) return ec;
  sd_->assign(held_fd_, ec);
  if (!ec) sd_->non_blocking(true, ec);
  if (!ec) held_fd_ = -1;
  return ec;
}

// A hold takes the descriptor out of the reactor: while it is registered, every arrival
// wakes the reactor's epoll_wait whether or not a read is waiting, and the hold would save
// nothing. Re-registering reports the data already there, so nothing is missed.
void PortLink::hold(std::shared_ptr<void> owner) {
  // Not with a write in flight: releasing would abort it.
  if (held_fd_ < 0 && writes_in_flight_ == 0) held_fd_ = sd_->release();
  hold_timer_.expires_after(hold_);
  hold_timer_.async_wait([this, g = gen_, owner = std::move(owner)](const boost::system::error_code& e) mutable {
    if (e || g != gen_ || !sd_) return;
    read_now(false, std::move(owner));
  });
}

void PortLink::read_now(bool prompt, std::shared_ptr<void> owner) {
  const std::uint64_t g = gen_;
  for (;;) {
    const int fd = held_fd_ >= 0 ? held_fd_ : sd_->native_handle();
    const ssize_t r = ::read(fd, rbuf_.data(), rbuf_.size());
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      drained_mono_ns_ = common::monotonic_ns_now();
      wait_for_data(std::move(owner));
      return;
    }
    if (r <= 0) {  // 0: hang-up (VMIN=1, see serial_port.cpp)
      const boost::system::error_code ec =
          r == 0 ? boost::system::error_code(asio::error::eof)
                 : boost::system::error_code(errno, boost::system::system_category());
      handlers_.io_error(io_fault(device_, name(), "read", ec));
      return;
    }
    const auto n = static_cast<std::size_t>(r);
    const ReadInfo info{common::monotonic_ns_now(), common::unix_ns_now(), drained_mono_ns_, prompt};
    const bool drained = n < rbuf_.size();
    if (drained) drained_mono_ns_ = info.mono_ns;
    const Next next = handlers_.bytes(Bytes(rbuf_.data(), n), info);
    if (g != gen_) return;  // the driver closed (or reopened) the port on what it read
    if (!drained) {  // more is waiting: read it now
      prompt = false;
      continue;
    }
    if (next == Next::after_hold && hold_.count() > 0) hold(std::move(owner));
    else wait_for_data(std::move(owner));
    return;
  }
}

void PortLink::write(const std::string& buf, std::shared_ptr<void> owner, std::function<void(bool)> done) {
  // In a hold, the write needs the descriptor registered (the hold's read still comes); a
  // failure shows as the write's own error.
  reregister();
  ++writes_in_flight_;
  asio::async_write(*sd_, asio::buffer(buf),
                    [this, g = gen_, owner = std::move(owner), done = std::move(done)](const boost::system::error_code& ec,
                                                                                       std::size_t) {
                      if (g != gen_) return;
                      --writes_in_flight_;
                      done(!ec);
                      if (ec && ec != asio::error::operation_aborted)
                        handlers_.io_error(io_fault(device_, name(), "write", ec));
                    });
}

}  // namespace rig::daq::detail
