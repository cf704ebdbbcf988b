#include "port_link.hpp"

#include <unistd.h>

#include <boost/asio/write.hpp>

#include "io_errors.hpp"
#include "rig/common/time.hpp"

namespace rig::daq::detail {

namespace asio = boost::asio;

PortLink::PortLink(asio::io_context& io, std::string device, SerialSettings serial, Handlers handlers)
    : io_(io), device_(std::move(device)), handlers_(std::move(handlers)), serial_(std::move(serial)) {}

common::Status PortLink::open(std::shared_ptr<void> owner) {
  if (sd_) return common::ok_status();
  auto p = open_serial(serial_);
  if (!p) return p.error();
  path_ = p->path;
  boost::system::error_code ec;
  sd_.emplace(io_);
  sd_->assign(p->fd, ec);
  if (ec) {
    ::close(p->fd);
    sd_.reset();
    return make_error(errc::open_failed, device_ + " port " + path_ + ": " + ec.message());
  }
  ++gen_;
  start_read(std::move(owner));
  return common::ok_status();
}

void PortLink::close() {
  if (!sd_) return;
  ++gen_;
  boost::system::error_code ec;
  sd_->cancel(ec);
  sd_->close(ec);
  sd_.reset();
}

void PortLink::start_read(std::shared_ptr<void> owner) {
  sd_->async_read_some(asio::buffer(rbuf_), [this, g = gen_, owner](const boost::system::error_code& ec,
                                                                     std::size_t n) mutable {
    on_read(g, ec, n, std::move(owner));
  });
}

void PortLink::on_read(std::uint64_t g, const boost::system::error_code& ec, std::size_t n,
                       std::shared_ptr<void> owner) {
  if (g != gen_ || !sd_) return;
  if (ec) {
    if (ec != asio::error::operation_aborted) handlers_.io_error(io_fault(device_, name(), "read", ec));
    return;
  }
  handlers_.bytes(Bytes(rbuf_.data(), n), common::monotonic_ns_now(), common::unix_ns_now());
  if (g != gen_) return;  // the driver closed (or reopened) the port on what it read
  start_read(std::move(owner));
}

void PortLink::write(const std::string& buf, std::shared_ptr<void> owner, std::function<void(bool)> done) {
  asio::async_write(*sd_, asio::buffer(buf),
                    [this, g = gen_, owner = std::move(owner), done = std::move(done)](const boost::system::error_code& ec,
                                                                                       std::size_t) {
                      if (g != gen_) return;
                      done(!ec);
                      if (ec && ec != asio::error::operation_aborted)
                        handlers_.io_error(io_fault(device_, name(), "write", ec));
                    });
}

}  // namespace rig::daq::detail
