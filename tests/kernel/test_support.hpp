#pragma once

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace sortcell::test {

inline std::string fake(const std::string& name) {
  return std::string(SORTCELL_FAKE_PLUGIN_DIR) + "/libsortcell_" + name + ".so";
}
inline std::string broken(const std::string& name) {
  return std::string(SORTCELL_FAKE_PLUGIN_DIR) + "/broken/libsortcell_" + name + ".so";
}

// A scratch folder inside the build tree (not /tmp: the trust rule refuses
// plugins in world-writable folders), removed at the end of the test.
class Scratch {
 public:
  Scratch() {
    std::random_device rd;
    path_ = std::filesystem::path(SORTCELL_TEST_BINARY_DIR) /
            ("scratch-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
    ::chmod(path_.c_str(), 0755);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    auto p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace sortcell::test
