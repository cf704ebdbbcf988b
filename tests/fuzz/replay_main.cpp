// A main() for the fuzz targets without libFuzzer: feeds every file named on the command
// line (directories: every regular file in them, sorted) to LLVMFuzzerTestOneInput once.
// This is how the seed corpora and regressions/<target>/ (inputs that once crashed a
// target) run as ordinary tests in every build, with gcc or clang, sanitized or not.
// Fails (exit 1) when a path named does not exist or the first one holds no input.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  // A path that is not there (a corpus renamed or lost) would replay nothing and pass:
  // every path named must exist, and the first one (the seed corpus) must hold an input.
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    const std::size_t before = files.size();
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
    } else if (fs::exists(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: %s does not exist\n", p.c_str());
      return 1;
    }
    if (i == 1 && files.size() == before) {
      std::fprintf(stderr, "replay: the seed corpus %s holds no input\n", p.c_str());
      return 1;
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay %s (%zu bytes)\n", f.c_str(), bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu input(s) without a failure\n", files.size());
  return 0;
}
