// rig ports: the serial ports libserialport sees (path, description, transport, USB
// VID:PID, serial number), to find the indicator and the stand and to write the
// usb:VVVV:PPPP[:SERIAL] form into rigd's config.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "command_registry.hpp"
#include "rig/daq/serial_port.hpp"

namespace {

std::string hex4(int v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v & 0xffff);
  return b;
}

void add_ports_commands(CLI::App& app, rig::cli::GlobalOptions&) {
  auto* ports = app.add_subcommand("ports", "List the serial ports (as libserialport sees them)");
  static bool json = false;
  ports->add_flag("--json", json, "print a JSON array");
  ports->callback([] {
    const auto list = rig::daq::list_ports();
    if (json) {
      auto arr = nlohmann::json::array();
      for (const auto& p : list) {
        nlohmann::json j{{"path", p.path}, {"description", p.description}, {"transport", p.transport}};
        if (p.usb_vid >= 0) {
          j["usb_vid"] = hex4(p.usb_vid);
          j["usb_pid"] = hex4(p.usb_pid);
          j["serial_number"] = p.serial_number;
          j["manufacturer"] = p.manufacturer;
          j["product"] = p.product;
          j["selector"] = "usb:" + hex4(p.usb_vid) + ":" + hex4(p.usb_pid) +
                          (p.serial_number.empty() ? "" : ":" + p.serial_number);
        }
        arr.push_back(std::move(j));
      }
      std::cout << arr.dump(2) << "\n";
      return;
    }
    if (list.empty()) {
      std::cout << "no serial ports found (pseudo-terminals such as rig-emulate's are not listed)\n";
      return;
    }
    std::printf("%-20s %-10s %-9s %-16s %s\n", "PATH", "TRANSPORT", "VID:PID", "SERIAL", "DESCRIPTION");
    for (const auto& p : list) {
      const std::string vidpid = p.usb_vid >= 0 ? hex4(p.usb_vid) + ":" + hex4(p.usb_pid) : "-";
      std::printf("%-20s %-10s %-9s %-16s %s\n", p.path.c_str(), p.transport.c_str(), vidpid.c_str(),
                  p.serial_number.empty() ? "-" : p.serial_number.c_str(), p.description.c_str());
    }
  });
}

const bool registered = rig::cli::register_group("ports", &add_ports_commands);

}  // namespace
