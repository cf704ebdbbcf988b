#pragma once
// The shortest text that reads back as the same double (std::to_chars): "500", "0.2",
// "882.6", not std::to_string's "882.600000". For messages and method files.
#include <charconv>
#include <string>

namespace rig::common::detail {

inline std::string shortest_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace rig::common::detail
