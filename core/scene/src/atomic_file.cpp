#include "sortcell/scene/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace sortcell::scene {
namespace {

std::string errno_text() { return std::strerror(errno); }

// Unique within the process and across processes (pid), so concurrent writers
// of different files in one folder never share a temporary.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "." + string.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return path.parent_path() / name;
}

}  // namespace

Status write_file_atomic(const std::filesystem::path& path, std::string_view contents) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      return make_error(path.string() + ": error: cannot create folder '" +
                        path.parent_path().string() + "': " + ec.message());
    }
  }
  const auto tmp = temporary_beside(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return make_error(path.string() + ": error: cannot write: " + errno_text());
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errno_text();
      ::close(fd);
      std::filesystem::remove(tmp, ec);
      return make_error(path.string() + ": error: cannot write: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = errno_text();
    std::filesystem::remove(tmp, ec);
    return make_error(path.string() + ": error: cannot write: " + why);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return make_error(path.string() + ": error: cannot replace: " + ec.message());
  }
  return {};
}

}  // namespace sortcell::scene
