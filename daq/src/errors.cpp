#include "rig/daq/errors.hpp"

namespace rig::daq {
namespace {

class DaqCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return "rig.daq"; }
  std::string message(int ev) const override {
    switch (static_cast<errc>(ev)) {
      case errc::port_not_found: return "serial port not found";
      case errc::ambiguous_port: return "more than one serial port matches";
      case errc::open_failed: return "serial port could not be opened";
      case errc::configure_failed: return "serial port could not be configured";
      case errc::bad_settings: return "invalid serial or instrument settings";
      case errc::not_open: return "port is not open";
      case errc::io_error: return "serial I/O error";
      case errc::port_vanished: return "serial port vanished";
      case errc::reply_timeout: return "instrument did not reply in time";
      case errc::device_refused: return "instrument could not execute the command";
      case errc::unknown_command: return "instrument did not understand the command";
      case errc::not_supported: return "not supported in this mode";
      case errc::bad_argument: return "value cannot be sent in this wire format";
      case errc::port_busy: return "serial port is in use by another process";
    }
    return "unknown rig.daq error";
  }
};

}  // namespace

const std::error_category& daq_category() noexcept {
  static const DaqCategory c;
  return c;
}

}  // namespace rig::daq
