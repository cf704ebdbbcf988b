#pragma once
// Whole-file reads and writes for tests that look at what a program left on disk.
#include <filesystem>
#include <string>

namespace rig::test {

// The file's bytes; "" if it cannot be opened.
std::string read_file(const std::filesystem::path& path);
// Replaces the file's contents with `bytes`.
void write_file(const std::filesystem::path& path, const std::string& bytes);

}  // namespace rig::test
