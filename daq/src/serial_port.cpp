// Serial ports through libserialport; pseudo-terminals through termios.
//
// Why the pty fallback: libserialport 0.1.1 (Debian 12) looks every port up in sysfs, so
// sp_get_port_by_name() fails with SP_ERR_ARG on /dev/pts/N (there is no sysfs entry for a
// pty), and its sp_set_config() issues modem-control ioctls a pty does not implement. The
// tests and the emulators use ptys, so a path that resolves to /dev/pts/* (or /dev/ptmx
// slave) is opened with open(2) and configured with termios directly; every real port
// goes through libserialport.
#include "rig/daq/serial_port.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <libserialport.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "port_claim.hpp"
#include "rig/daq/errors.hpp"

namespace rig::daq {
namespace {

std::string sp_err() {
  char* m = sp_last_error_message();
  std::string s = m ? m : "unknown error";
  sp_free_error_message(m);
  return s;
}

std::string real_path(const std::string& p) {
  char buf[PATH_MAX];
  if (::realpath(p.c_str(), buf)) return buf;
  return p;
}

bool is_pty(const std::string& resolved) { return resolved.rfind("/dev/pts/", 0) == 0; }

// VMIN=1, VTIME=0: with VMIN=0 a tty read(2) with no data returns 0 even on an O_NONBLOCK
// descriptor, which Asio (it reads speculatively) would take for end-of-file. With VMIN=1 an
// empty non-blocking read fails with EAGAIN, and 0 is only returned on a real hang-up.
void set_blocking_read_semantics(termios& t) {
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
}

speed_t termios_speed(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
  }
  return B9600;
}

common::Result<OpenPort> open_pty(const std::string& path, int baud, Framing fr) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0 && errno == EBUSY) return detail::port_busy(path);
  if (fd < 0)
    return make_error(errno == ENOENT ? errc::port_not_found : errc::open_failed,
                      "cannot open " + path + ": " + std::strerror(errno));
  // Claimed before it is configured: a port another rigd holds is left as it is.
  if (auto claimed = detail::claim_port(fd, path, false); !claimed) {
    ::close(fd);
    return claimed.error();
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return make_error(errc::configure_failed, "tcgetattr on " + path + ": " + std::strerror(e));
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  t.c_cflag |= CLOCAL | CREAD | (fr.data_bits == 7 ? CS7 : CS8);
  if (fr.parity != 'N') t.c_cflag |= PARENB;
  if (fr.parity == 'O') t.c_cflag |= PARODD;
  if (fr.stop_bits == 2) t.c_cflag |= CSTOPB;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  set_blocking_read_semantics(t);
  ::cfsetispeed(&t, termios_speed(baud));
  ::cfsetospeed(&t, termios_speed(baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd);
    return make_error(errc::configure_failed, "tcsetattr on " + path + ": " + std::strerror(e));
  }
  return OpenPort{fd, path, true};
}

common::Result<OpenPort> open_libserialport(const std::string& path, int baud, Framing fr) {
  sp_port* port = nullptr;
  if (sp_get_port_by_name(path.c_str(), &port) != SP_OK) {
    // libserialport looks the name up in sysfs: an absent device and one it does not take
    // for a serial port both fail here, with an errno message of no use (ENOENT, EINVAL).
    if (::access(path.c_str(), F_OK) != 0)
      return make_error(errc::port_not_found, "serial port " + path + " does not exist (unplugged? see `rig ports`)");
    return make_error(errc::port_not_found,
                      "serial port " + path + ": exists, but libserialport does not know it as a serial port");
  }
  auto fail = [&](errc code, const std::string& what) -> common::Result<OpenPort> {
    const std::string msg = what + " on " + path + ": " + sp_err();
    sp_close(port);
    sp_free_port(port);
    return make_error(code, msg);
  };
  if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
    if (sp_last_error_code() == EBUSY) {  // TIOCEXCL of the process holding it
      sp_free_port(port);
      return detail::port_busy(path);
    }
    const std::string msg = "cannot open " + path + ": " + sp_err();
    sp_free_port(port);
    return make_error(errc::open_failed, msg);
  }
  if (sp_set_baudrate(port, baud) != SP_OK) return fail(errc::configure_failed, "setting " + std::to_string(baud) + " baud");
  if (sp_set_bits(port, fr.data_bits) != SP_OK) return fail(errc::configure_failed, "setting data bits");
  const sp_parity par = fr.parity == 'E' ? SP_PARITY_EVEN : fr.parity == 'O' ? SP_PARITY_ODD : SP_PARITY_NONE;
  if (sp_set_parity(port, par) != SP_OK) return fail(errc::configure_failed, "setting parity");
  if (sp_set_stopbits(port, fr.stop_bits) != SP_OK) return fail(errc::configure_failed, "setting stop bits");
  if (sp_set_flowcontrol(port, SP_FLOWCONTROL_NONE) != SP_OK) return fail(errc::configure_failed, "disabling flow control");
  int raw = -1;
  if (sp_get_port_handle(port, &raw) != SP_OK) return fail(errc::open_failed, "getting the file descriptor");
  // Asio will own the descriptor: keep a duplicate (same open file description, so the
  // settings and the exclusive lock stay) and let libserialport close its own.
  const int fd = ::fcntl(raw, F_DUPFD_CLOEXEC, 0);
  if (fd < 0) return fail(errc::open_failed, std::string("dup: ") + std::strerror(errno));
  sp_close(port);
  sp_free_port(port);
  if (auto claimed = detail::claim_port(fd, path, true); !claimed) {
    ::close(fd);
    return claimed.error();
  }
  const int flags = ::fcntl(fd, F_GETFL);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  // libserialport leaves VMIN=0 (see set_blocking_read_semantics).
  termios t{};
  if (::tcgetattr(fd, &t) == 0) {
    set_blocking_read_semantics(t);
    if (::tcsetattr(fd, TCSANOW, &t) != 0) {
      const int e = errno;
      ::close(fd);
      return make_error(errc::configure_failed, "tcsetattr(VMIN) on " + path + ": " + std::strerror(e));
    }
  }
  return OpenPort{fd, path, false};
}

std::string transport_name(sp_transport t) {
  switch (t) {
    case SP_TRANSPORT_NATIVE: return "native";
    case SP_TRANSPORT_USB: return "usb";
    case SP_TRANSPORT_BLUETOOTH: return "bluetooth";
  }
  return "unknown";
}

std::string str(const char* s) { return s ? s : ""; }

}  // namespace

common::Result<Framing> parse_framing(std::string_view s) {
  static constexpr std::string_view kAllowed[] = {"8N1", "7E1", "7O1", "7O2", "8E1", "8O1"};
  for (auto a : kAllowed) {
    if (s == a) return Framing{a[0] - '0', a[1], a[2] - '0'};
  }
  return make_error(errc::bad_settings, "framing '" + std::string(s) +
                                            "' is not one of 8N1, 7E1, 7O1, 7O2, 8E1, 8O1 (CI-600A menu 2204)");
}

bool supported_baud(int baud) {
  switch (baud) {
    case 1200: case 2400: case 4800: case 9600: case 19200: case 38400: case 57600: case 115200: return true;
  }
  return false;
}

std::optional<common::Result<UsbSelector>> parse_usb_selector(std::string_view port) {
  if (port.rfind("usb:", 0) != 0) return std::nullopt;
  auto bad = [&] {
    return std::optional<common::Result<UsbSelector>>(make_error(
        errc::bad_settings, "port '" + std::string(port) + "': expected usb:VVVV:PPPP[:SERIAL] (hex VID and PID)"));
  };
  std::string_view rest = port.substr(4);
  auto hex4 = [](std::string_view h, std::uint16_t& out) {
    if (h.size() != 4) return false;
    unsigned v = 0;
    for (char c : h) {
      v <<= 4;
      if (c >= '0' && c <= '9') v |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f') v |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= static_cast<unsigned>(c - 'A' + 10);
      else return false;
    }
    out = static_cast<std::uint16_t>(v);
    return true;
  };
  UsbSelector sel;
  if (rest.size() < 9 || rest[4] != ':' || !hex4(rest.substr(0, 4), sel.vid) || !hex4(rest.substr(5, 4), sel.pid))
    return bad();
  rest.remove_prefix(9);
  if (!rest.empty()) {
    if (rest[0] != ':' || rest.size() < 2) return bad();
    sel.serial = std::string(rest.substr(1));
  }
  return common::Result<UsbSelector>(sel);
}

namespace {
// The subsystem the kernel files character device major:minor under (the last element of
// /sys/dev/char/MAJ:MIN/subsystem), "" if sysfs does not say. UNIX 98 pty slaves (majors
// 136-143, Documentation/admin-guide/devices.txt) have no sysfs entry: tty.
std::string char_device_subsystem(dev_t rdev) {
  const unsigned maj = major(rdev), min = minor(rdev);
  if (maj >= 136 && maj <= 143) return "tty";
  const std::string link = "/sys/dev/char/" + std::to_string(maj) + ":" + std::to_string(min) + "/subsystem";
  char buf[PATH_MAX];
  const ssize_t n = ::readlink(link.c_str(), buf, sizeof buf - 1);
  if (n <= 0) return "";
  const std::string target(buf, static_cast<std::size_t>(n));
  return target.substr(target.rfind('/') + 1);
}
}  // namespace

std::optional<std::string> never_a_serial_port(std::string_view port) {
  if (port.empty()) return "no port given (leave the key out for the default, or name the device)";
  if (auto sel = parse_usb_selector(port)) {
    if (!sel->ok()) return sel->error().message;
    return std::nullopt;
  }
  const std::string path(port);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return std::nullopt;  // not plugged in (yet): rigd keeps trying
    if (errno == ENOTDIR) return path + ": a part of the path is not a folder";
    return std::nullopt;  // EACCES and the like: the open says why, and it may change
  }
  if (S_ISDIR(st.st_mode)) return path + " is a folder, not a serial device";
  if (S_ISREG(st.st_mode)) return path + " is a regular file, not a serial device";
  if (S_ISFIFO(st.st_mode)) return path + " is a fifo, not a serial device";
  if (S_ISSOCK(st.st_mode)) return path + " is a socket, not a serial device";
  if (S_ISBLK(st.st_mode)) return path + " is a block device (a disk), not a serial device";
  if (S_ISCHR(st.st_mode)) {
    const std::string sub = char_device_subsystem(st.st_rdev);
    if (!sub.empty() && sub != "tty")
      return path + " is a character device of the kernel's '" + sub + "' subsystem, not a serial (tty) device";
  }
  return std::nullopt;
}

std::vector<PortInfo> list_ports() {
  std::vector<PortInfo> out;
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) return out;
  for (int i = 0; ports[i]; ++i) {
    sp_port* p = ports[i];
    PortInfo info;
    info.path = str(sp_get_port_name(p));
    info.description = str(sp_get_port_description(p));
    const sp_transport t = sp_get_port_transport(p);
    info.transport = transport_name(t);
    if (t == SP_TRANSPORT_USB) {
      int vid = -1, pid = -1;
      if (sp_get_port_usb_vid_pid(p, &vid, &pid) == SP_OK) {
        info.usb_vid = vid;
        info.usb_pid = pid;
      }
      info.serial_number = str(sp_get_port_usb_serial(p));
      info.manufacturer = str(sp_get_port_usb_manufacturer(p));
      info.product = str(sp_get_port_usb_product(p));
    }
    info.by_id = serial_alias(info.path);
    out.push_back(std::move(info));
  }
  sp_free_port_list(ports);
  return out;
}

std::string serial_alias(const std::string& device, const std::string& dir) {
  std::error_code ec;
  const auto target = std::filesystem::canonical(device, ec);
  if (ec) return {};
  std::vector<std::string> names;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    if (!it->is_symlink(ec2)) continue;
    if (std::filesystem::canonical(it->path(), ec2) == target && !ec2) names.push_back(it->path().string());
  }
  if (names.empty()) return {};
  return *std::min_element(names.begin(), names.end());
}

common::Result<std::string> resolve_port(const std::string& port) {
  auto sel = parse_usb_selector(port);
  if (!sel) return port;
  if (!sel->ok()) return sel->error();
  const UsbSelector& u = sel->value();
  std::vector<PortInfo> matches;
  for (auto& p : list_ports()) {
    if (p.usb_vid == u.vid && p.usb_pid == u.pid && (!u.serial || p.serial_number == *u.serial))
      matches.push_back(p);
  }
  if (matches.empty())
    return make_error(errc::port_not_found, "no serial port matches " + port + " (see `rig ports`)");
  if (matches.size() > 1) {
    std::ostringstream m;
    m << port << " matches " << matches.size() << " ports (";
    for (std::size_t i = 0; i < matches.size(); ++i)
      m << (i ? ", " : "") << matches[i].path << " serial '" << matches[i].serial_number << "'";
    m << "): add the serial number, usb:VVVV:PPPP:SERIAL";
    return make_error(errc::ambiguous_port, m.str());
  }
  return matches.front().path;
}

common::Result<OpenPort> open_serial(const SerialSettings& s) {
  if (s.port.empty()) return make_error(errc::bad_settings, "no serial port configured");
  if (!supported_baud(s.baud))
    return make_error(errc::bad_settings, "port " + s.port + ": baud " + std::to_string(s.baud) +
                                              " is not one of 1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200");
  auto fr = parse_framing(s.framing);
  if (!fr) return make_error(errc::bad_settings, "port " + s.port + ": " + fr.error().message);
  auto path = resolve_port(s.port);
  if (!path) return path.error();
  const std::string resolved = real_path(*path);
  if (is_pty(resolved)) return open_pty(*path, s.baud, *fr);
  return open_libserialport(*path, s.baud, *fr);
}

}  // namespace rig::daq
