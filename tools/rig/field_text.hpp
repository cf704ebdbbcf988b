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

// Rows of cells in columns as wide as their widest cell, two spaces apart, the last column
// unpadded (`rig ports`, `rig probe`). Cells are printed as given (escape with shown()).
template <class Row> void print_columns(std::ostream& os, const std::vector<Row>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows) {
    width.resize(std::max(width.size(), r.size()), 0);
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c) {
      line += r[c];
      if (c + 1 < r.size()) line += std::string(width[c] - r[c].size() + 2, ' ');
    }
    os << line << "\n";
  }
}

}  // namespace rig::cli
