// A folder of a test's own under the system's temporary folder (CTest runs
// tests in parallel), removed with everything in it.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace sortcell::conformance {

struct TempDir {
  explicit TempDir(const std::string& prefix = "sortcell-test") : path(unique_path(prefix)) {
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path path;

 private:
  static std::filesystem::path unique_path(const std::string& prefix) {
    std::random_device rd;
    return std::filesystem::temp_directory_path() /
           (prefix + "-" + std::to_string(rd()) + "-" + std::to_string(rd()));
  }
};

}  // namespace sortcell::conformance
