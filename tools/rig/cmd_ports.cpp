// rig ports: the serial ports libserialport sees (path, transport, USB VID:PID, serial
// number, manufacturer, product, udev's /dev/serial/by-id link), to find the indicator and
// the stand and to write a stable name (the by-id link, or the usb:VVVV:PPPP[:SERIAL]
// form) into rigd's config.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <vector>

#include "command_registry.hpp"
#include "field_text.hpp"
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
        if (!p.by_id.empty()) j["by_id"] = p.by_id;
        arr.push_back(std::move(j));
      }
      std::cout << arr.dump(2) << "\n";
      return;
    }
    if (list.empty()) {
      std::cout << "no serial ports found (pseudo-terminals such as rig-emulate's are not listed)\n";
      return;
    }
    // One row a port; a value a port does not have (a native port has no USB ids, an
    // adapter may have no serial number, a port no by-id link) is "-". Columns as wide as
    // their widest value, the by-id link (the longest) last.
    using Row = std::array<std::string, 7>;
    std::vector<Row> rows{{"PATH", "TRANSPORT", "VID:PID", "SERIAL", "MANUFACTURER", "PRODUCT", "BY-ID"}};
    // The adapter's own strings (serial, manufacturer, product) with control characters
    // escaped: a device's descriptor cannot move the cursor.
    const auto or_dash = [](const std::string& v) { return v.empty() ? std::string("-") : rig::cli::shown(v); };
    for (const auto& p : list) {
      const bool usb = p.usb_vid >= 0;
      rows.push_back({p.path, or_dash(p.transport), usb ? hex4(p.usb_vid) + ":" + hex4(p.usb_pid) : "-",
                      or_dash(p.serial_number), or_dash(p.manufacturer), or_dash(p.product), or_dash(p.by_id)});
    }
    rig::cli::print_columns(std::cout, rows);
  });
}

const bool registered = rig::cli::register_group("ports", &add_ports_commands);

}  // namespace
