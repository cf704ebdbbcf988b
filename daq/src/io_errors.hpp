#pragma once
// Maps a read/write failure on a serial descriptor to the driver's fault.
#include <boost/asio/error.hpp>
#include <cerrno>
#include <string>
#include <system_error>

#include "rig/daq/errors.hpp"

namespace rig::daq::detail {

// EOF (pty master closed), EIO (USB adapter unplugged / pty hung up), EBADF, ENXIO, ENODEV:
// the port is gone. Anything else is an I/O error on a port that may still exist.
inline bool port_gone(const boost::system::error_code& ec) {
  if (ec == boost::asio::error::eof || ec == boost::asio::error::bad_descriptor) return true;
  if (ec.category() == boost::system::system_category()) {
    const int v = ec.value();
    return v == EIO || v == ENXIO || v == ENODEV || v == EBADF || v == EPIPE;
  }
  return false;
}

inline common::Error io_fault(const std::string& what, const std::string& port, const std::string& op,
                              const boost::system::error_code& ec) {
  if (port_gone(ec))
    return make_error(errc::port_vanished, what + " port " + port + " vanished (" + op + ": " + ec.message() + ")");
  return make_error(errc::io_error, what + " port " + port + ": " + op + " failed: " + ec.message());
}

}  // namespace rig::daq::detail
