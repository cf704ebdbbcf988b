#pragma once
// Error codes of the instrument layer (category "rig.daq"). The acquisition path reports
// failures as rig::common::Error{code, message}; the message names the port and what
// failed, the code lets the daemon tell a vanished port from a silent instrument.
#include <string>
#include <system_error>

#include "rig/common/result.hpp"

namespace rig::daq {

enum class errc {
  port_not_found = 1,   // no such path, or no USB port matches usb:VVVV:PPPP[:SERIAL]
  ambiguous_port,       // usb:VVVV:PPPP matches more than one port: add :SERIAL
  open_failed,          // open(2)/sp_open refused (busy, permission, ...)
  configure_failed,     // baud/framing could not be applied
  bad_settings,         // baud not in 1200..115200, unknown framing, bad device id...
  not_open,             // operation on a closed driver
  io_error,             // read/write failed for another reason
  port_vanished,        // EOF / EIO / EBADF: the device went away (USB unplugged, pty closed)
  reply_timeout,        // the instrument did not answer within reply_timeout
  device_refused,       // CI-600A answered '!' (could not execute, e.g. unstable)
  unknown_command,      // CI-600A answered '?' (command not understood / wrong mode)
  not_supported,        // e.g. zero/tare while the indicator streams (no command channel)
  bad_argument,         // value outside what the wire format can carry
  port_busy,            // another process holds the port (flock), e.g. a second rigd
};

const std::error_category& daq_category() noexcept;
inline std::error_code make_error_code(errc e) noexcept { return {static_cast<int>(e), daq_category()}; }

// Builds the acquisition-path error value.
inline common::Error make_error(errc e, std::string message) {
  return common::Error{make_error_code(e), std::move(message)};
}

}  // namespace rig::daq

template <>
struct std::is_error_code_enum<rig::daq::errc> : std::true_type {};
