#pragma once
// The readable form of one record (`rig show`, `rig specimen show`): aligned "key: value"
// lines, stored text escaped so that a control character in an old record cannot move the
// cursor or forge a line (rig/common/text.hpp).
#include <algorithm>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "rig/common/text.hpp"

namespace rig::cli {

using Fields = std::vector<std::pair<std::string, std::string>>;

// Stored text as it may be printed: control characters as visible escapes.
inline std::string shown(const std::string& stored) { return rig::common::escape_controls(stored); }

// "  key:   value" with the values in one column; the values are printed as given (escape
// stored text with shown() first).
inline void print_fields(std::ostream& os, const Fields& fields, const std::string& indent = "  ") {
  std::size_t width = 0;
  for (const auto& f : fields) width = std::max(width, f.first.size());
  for (const auto& [key, value] : fields)
    os << indent << key << ":" << std::string(width - key.size() + 1, ' ') << value << "\n";
}

}  // namespace rig::cli
