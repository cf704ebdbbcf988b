#pragma once
// Exclusive use of an open serial port: one rigd per port, and no other program writing
// to the stand while rigd drives it.
#include <string>

#include "rig/common/result.hpp"

namespace rig::daq::detail {

// A non-blocking flock(LOCK_EX) on the descriptor (binds root too, and any program that also
// flocks) and, for a real tty (`exclusive_tty`), TIOCEXCL: further open(2)s fail with
// EBUSY except for root. Not on a pty: its slave keeps the flag while the master stays
// open, so a non-root rigd could not reopen the port it closed. errc::port_busy, naming the
// holder's pid and command line when /proc/locks shows it, if another descriptor holds the
// lock; `fd` stays open either way (the caller closes it).
common::Status claim_port(int fd, const std::string& path, bool exclusive_tty);

// errc::port_busy for a port open(2) refused with EBUSY (TIOCEXCL set by its holder).
common::Error port_busy(const std::string& path);

}  // namespace rig::daq::detail
