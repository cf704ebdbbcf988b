#pragma once
// Whole-file reads and writes for tests that look at what a program left on disk, and a
// shell command run with its output kept in a log.
#include <filesystem>
#include <string>

namespace rig::test {

// The file's bytes; "" if it cannot be opened.
std::string read_file(const std::filesystem::path& path);
// Replaces the file's contents with `bytes`.
void write_file(const std::filesystem::path& path, const std::string& bytes);
// Runs `command` in the shell with its stdout and stderr appended to `log`, after a
// "$ command" line; returns std::system's status (0: the command succeeded).
int run_logged(const std::string& command, const std::filesystem::path& log);

}  // namespace rig::test
