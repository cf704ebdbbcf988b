#include "rig/daq/line_framer.hpp"

namespace rig::daq {

std::vector<std::string> LineFramer::push(Bytes bytes) {
  std::vector<std::string> out;
  push(bytes, out);
  return out;
}

void LineFramer::push(Bytes bytes, std::vector<std::string>& lines) {
  for (std::uint8_t c : bytes) {
    if (c == '\n') {
      if (overlong_) {
        discarded_ += 1;
        overlong_ = false;
      } else {
        lines.push_back(std::move(cur_));
      }
      cur_.clear();
      continue;
    }
    if (c == '\r') continue;  // CR of CR LF (a CR without LF is dropped too)
    if (overlong_) {
      ++discarded_;
      continue;
    }
    cur_.push_back(static_cast<char>(c));
    if (cur_.size() > max_line_) {
      discarded_ += cur_.size();
      cur_.clear();
      overlong_ = true;
    }
  }
}

}  // namespace rig::daq
