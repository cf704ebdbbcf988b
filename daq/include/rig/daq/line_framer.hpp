#pragma once
// Splits a byte stream into CR LF terminated lines (the ESM303's replies). A bare LF also
// ends a line (tolerance); a lone CR is dropped. Lines longer than `max_line` bytes are
// garbage (no reply of the stand is that long): they are discarded and counted.
#include <cstdint>
#include <string>
#include <vector>

#include "rig/daq/ci600_frame.hpp"  // Bytes

namespace rig::daq {

class LineFramer {
 public:
  explicit LineFramer(std::size_t max_line = 64) : max_line_(max_line) {}
  void push(Bytes bytes, std::vector<std::string>& lines);
  std::vector<std::string> push(Bytes bytes);
  std::uint64_t discarded_bytes() const { return discarded_; }
  std::size_t buffered_bytes() const { return cur_.size(); }
  void reset() { cur_.clear(); overlong_ = false; }

 private:
  std::size_t max_line_;
  std::string cur_;
  bool overlong_ = false;  // inside a line that already exceeded max_line_
  std::uint64_t discarded_ = 0;
};

}  // namespace rig::daq
