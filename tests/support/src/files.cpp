#include "rig/test/files.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>

namespace rig::test {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << bytes;
}

int run_logged(const std::string& command, const std::filesystem::path& log) {
  std::ofstream(log, std::ios::app) << "\n$ " << command << "\n";
  return std::system((command + " >>" + log.string() + " 2>&1").c_str());
}

}  // namespace rig::test
