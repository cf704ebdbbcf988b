#pragma once
// A fresh private directory for one test: /tmp/<prefix>-XXXXXX (mkdtemp, mode 0700),
// removed with everything in it when the test passed, kept (and named on stderr) when it
// failed so its logs and database can be read. Under /tmp rather than $TMPDIR: the
// fixtures put Unix sockets in it, whose paths must stay under 108 bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace rig::test {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "rig-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A GoogleTest fixture owning one TempDir; path("x.db") is a file in it.
class TempDirTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  TempDir dir_;
};

}  // namespace rig::test
