#pragma once
// Serial transport: opening and configuring a port (libserialport; termios for
// pseudo-terminals), and listing the ports libserialport sees. The drivers hand the
// returned file descriptor to a boost::asio::posix::stream_descriptor.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/result.hpp"

namespace rig::daq {

struct SerialSettings {
  // A device path ("/dev/ttyUSB0", "/dev/pts/3", a symlink to either), or
  // "usb:VVVV:PPPP[:SERIAL]" (hex VID:PID, optional serial number) matched through
  // libserialport's enumeration.
  std::string port;
  int baud = 9600;              // CI-600A menu 2203: 1200..115200; the manual states no factory default
  std::string framing = "8N1";  // CI-600A menu 2204: 8N1, 7E1, 7O1, 7O2, 8E1, 8O1
};

struct Framing {
  int data_bits = 8;
  char parity = 'N';  // 'N', 'E', 'O'
  int stop_bits = 1;
};
// Only the six framings of CI-600A menu 2204 (the ESM303 uses 8N1).
common::Result<Framing> parse_framing(std::string_view s);
// The standard rates from 1200 to 115200.
bool supported_baud(int baud);

struct UsbSelector {
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  std::optional<std::string> serial;
};
// "usb:0403:6001" or "usb:0403:6001:A50285BI". nullopt if `port` does not start with
// "usb:"; an error if it does but is malformed.
std::optional<common::Result<UsbSelector>> parse_usb_selector(std::string_view port);

struct PortInfo {
  std::string path;         // /dev/ttyUSB0
  std::string description;  // libserialport's description
  std::string transport;    // "native", "usb", "bluetooth", "unknown"
  int usb_vid = -1;         // -1 when not USB
  int usb_pid = -1;
  std::string serial_number;  // USB serial number (may be empty)
  std::string manufacturer;
  std::string product;
  std::string by_id;          // its /dev/serial/by-id/ link (udev's stable name), or empty
};
std::vector<PortInfo> list_ports();
// The symlink in `dir` (udev's /dev/serial/by-id) that resolves to `device`, or empty
// when none does (a native port, a pseudo-terminal, a system without udev). With several,
// the first by name.
std::string serial_alias(const std::string& device, const std::string& dir = "/dev/serial/by-id");
// Why `port` can never be a serial port, or nothing if it may be one (now or once
// plugged in): empty; a malformed usb: selector; a path that is a directory, a regular
// file, a fifo, a socket or a block device; a character device the kernel files under
// another subsystem than tty (/dev/null is "mem"). An absent path is not refused: an
// adapter may be plugged in later. Looks at the file system only, never opens the port.
std::optional<std::string> never_a_serial_port(std::string_view port);

// "usb:VVVV:PPPP[:SERIAL]" -> the device path; a path is returned unchanged.
common::Result<std::string> resolve_port(const std::string& port);

// An open, configured port: raw mode, no flow control, O_NONBLOCK, close-on-exec.
struct OpenPort {
  int fd = -1;           // owned by the caller (hand it to a stream_descriptor)
  std::string path;      // the device path actually opened
  bool via_termios = false;  // true for pseudo-terminals (see serial_port.cpp)
};
common::Result<OpenPort> open_serial(const SerialSettings& s);

}  // namespace rig::daq
