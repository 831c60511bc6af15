#pragma once
// File helpers for tests of every module: read a whole file, make a fresh temporary folder.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace vsg::testing {

/// The whole content of `p` ("" when it cannot be read).
inline std::string ReadWholeFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty temporary folder for one test, named after the process and `tag`.
inline std::filesystem::path TestDir(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vsgrasp_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A fresh, empty temporary folder named after the process and `tag`, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) : path_(TestDir(tag)) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace vsg::testing
