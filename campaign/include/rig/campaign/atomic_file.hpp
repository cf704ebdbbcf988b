#pragma once
// Files other processes read while they are written (results, manifests): a temporary file
// in the same folder, fsync, rename over the name, fsync of the folder; a reader sees the old
// file or the whole new one, never a part.
#include <string>

namespace rig::campaign {

void write_file_atomic(const std::string& path, const std::string& text);  // throws std::runtime_error
std::string read_file(const std::string& path);                              // throws std::runtime_error

}  // namespace rig::campaign
