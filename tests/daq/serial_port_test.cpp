// Serial transport: settings grammar, USB selectors, and both opening paths.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "pty_pair.hpp"
#include "rig/daq/errors.hpp"
#include "rig/daq/serial_port.hpp"

using namespace rig::daq;

TEST(SerialSettings, FramingsOfMenu2204) {
  auto f = parse_framing("7O2");
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->data_bits, 7);
  EXPECT_EQ(f->parity, 'O');
  EXPECT_EQ(f->stop_bits, 2);
  for (auto s : {"8N1", "7E1", "7O1", "7O2", "8E1", "8O1"}) EXPECT_TRUE(parse_framing(s).ok()) << s;
  for (auto s : {"8N2", "7N1", "8n1", "", "8N1 "}) EXPECT_FALSE(parse_framing(s).ok()) << s;
  for (int b : {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200}) EXPECT_TRUE(supported_baud(b));
  for (int b : {0, 300, 600, 14400, 230400}) EXPECT_FALSE(supported_baud(b));
}

TEST(SerialSettings, UsbSelectors) {
  EXPECT_FALSE(parse_usb_selector("/dev/ttyUSB0"));
  auto a = parse_usb_selector("usb:0403:6001");
  ASSERT_TRUE(a && a->ok());
  EXPECT_EQ(a->value().vid, 0x0403);
  EXPECT_EQ(a->value().pid, 0x6001);
  EXPECT_FALSE(a->value().serial);
  auto b = parse_usb_selector("usb:10C4:ea60:A50285BI");
  ASSERT_TRUE(b && b->ok());
  EXPECT_EQ(b->value().vid, 0x10C4);
  EXPECT_EQ(b->value().serial, "A50285BI");
  for (auto bad : {"usb:", "usb:403:6001", "usb:0403-6001", "usb:0403:600g", "usb:0403:6001:", "usb:0403:6001x"}) {
    auto r = parse_usb_selector(bad);
    ASSERT_TRUE(r) << bad;
    EXPECT_FALSE(r->ok()) << bad;
  }
  EXPECT_EQ(resolve_port("/dev/ttyS7").value(), "/dev/ttyS7");
  EXPECT_EQ(resolve_port("usb:dead:beef").error().code, errc::port_not_found);
}

// Values that can never be a serial port are refused with the reason (rigd refuses them at
// start-up); an absent device may still be plugged in, and a tty is a tty.
TEST(SerialPort, ValuesThatCanNeverBeASerialPortAreNamedAsSuch) {
  char dir_template[] = "/tmp/rig-port-XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template, file = dir + "/regular";
  { FILE* f = std::fopen(file.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"", "no port given"},
      {"usb:ZZZZ:1234", "expected usb:VVVV:PPPP"},
      {dir, "is a folder"},
      {file, "is a regular file"},
      {file + "/tty0", "not a folder"},
      {"/dev/null", "'mem' subsystem"},
  };
  for (const auto& [port, why] : refused) {
    const auto problem = never_a_serial_port(port);
    ASSERT_TRUE(problem) << "'" << port << "' accepted";
    EXPECT_NE(problem->find(why), std::string::npos) << port << ": " << *problem;
  }
  test::PtyPair pty;
  for (const std::string port : {pty.slave_path(), std::string("/dev/ttyUSB-not-plugged-in"), std::string("usb:0403:6001")})
    EXPECT_FALSE(never_a_serial_port(port)) << port << ": " << never_a_serial_port(port).value_or("");
  // What the open says of a path libserialport does not take for a port: not "not found".
  const auto opened = open_serial({"/dev/null", 9600, "8N1"});
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().message.find("No such file"), std::string::npos) << opened.error().message;
  const auto absent = open_serial({"/dev/ttyUSB-not-plugged-in", 9600, "8N1"});
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(absent.error().message.find("does not exist"), std::string::npos) << absent.error().message;
  std::remove(file.c_str());
  ::rmdir(dir.c_str());
}

// rig ports shows each port's udev by-id link: the symlink of the folder that resolves to
// the device, also through a relative link and a chain of them (udev's point at
// ../../ttyUSB0); none for a device no link names, nor without the folder.
TEST(SerialPort, ByIdAliasIsTheLinkThatResolvesToTheDevice) {
  char dir_template[] = "/tmp/rig-by-id-XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::string top = dir_template, dir = top + "/by-id", hop = top + "/hop";
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  test::PtyPair a, b;
  const std::string alias = dir + "/usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0";
  const std::string other = dir + "/usb-Prolific_USB-Serial_Controller-if00-port0";
  const std::string dangling = dir + "/usb-dangling";
  ASSERT_EQ(::symlink(a.slave_path().c_str(), hop.c_str()), 0);
  ASSERT_EQ(::symlink("../hop", alias.c_str()), 0);
  ASSERT_EQ(::symlink(b.slave_path().c_str(), other.c_str()), 0);
  ASSERT_EQ(::symlink("/dev/ttyUSB-not-plugged-in", dangling.c_str()), 0);
  EXPECT_EQ(serial_alias(a.slave_path(), dir), alias);
  EXPECT_EQ(serial_alias(b.slave_path(), dir), other);
  EXPECT_EQ(serial_alias("/dev/null", dir), "");
  EXPECT_EQ(serial_alias("/dev/ttyUSB-not-plugged-in", dir), "");
  EXPECT_EQ(serial_alias(a.slave_path(), top + "/absent"), "");
  for (const auto& f : {alias, other, dangling, hop}) ::unlink(f.c_str());
  ::rmdir(dir.c_str());
  ::rmdir(top.c_str());
}

TEST(SerialPort, PseudoTerminalGetsRawTermios) {
  test::PtyPair pty;
  auto p = open_serial({pty.slave_path(), 19200, "7E1"});
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->via_termios);
  termios t{};
  ASSERT_EQ(::tcgetattr(p->fd, &t), 0);
  // (Linux ptys do not keep character size and parity: the kernel resets them, so only the
  // raw mode, VMIN and the speed are checked here; the native-port test checks framing.)
  EXPECT_FALSE(t.c_lflag & (ICANON | ECHO));
  EXPECT_FALSE(t.c_oflag & OPOST);
  EXPECT_EQ(t.c_cc[VMIN], 1);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B19200));
  ::close(p->fd);
}

TEST(SerialPort, NativePortThroughLibserialport) {
  // Uses the first native port libserialport lists (a VM's /dev/ttyS0); skipped without one.
  for (const auto& info : list_ports()) {
    if (info.transport != "native") continue;
    auto p = open_serial({info.path, 38400, "8O1"});
    if (!p) GTEST_SKIP() << info.path << " cannot be opened here: " << p.error().message;
    EXPECT_FALSE(p->via_termios);
    termios t{};
    ASSERT_EQ(::tcgetattr(p->fd, &t), 0);
    EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_TRUE(t.c_cflag & PARENB);
    EXPECT_TRUE(t.c_cflag & PARODD);
    EXPECT_FALSE(t.c_cflag & CSTOPB);
    EXPECT_EQ(t.c_cc[VMIN], 1);  // see serial_port.cpp: VMIN=0 reads as EOF under Asio
    EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B38400));
    ::close(p->fd);
    return;
  }
  GTEST_SKIP() << "no native serial port on this machine";
}

// One process per port: a second open while the first descriptor is open is refused,
// naming the holder; once the first is closed the port opens again.
TEST(SerialPort, SecondOpenOfAHeldPortIsRefusedNamingTheHolder) {
  test::PtyPair pty;
  auto first = open_serial({pty.slave_path(), 9600, "8N1"});
  ASSERT_TRUE(first.ok()) << first.error().message;
  auto second = open_serial({pty.slave_path(), 9600, "8N1"});
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, errc::port_busy);
  EXPECT_NE(second.error().message.find("pid " + std::to_string(::getpid())), std::string::npos) << second.error().message;
  ::close(first->fd);
  auto again = open_serial({pty.slave_path(), 9600, "8N1"});
  ASSERT_TRUE(again.ok()) << again.error().message;
  ::close(again->fd);
}
