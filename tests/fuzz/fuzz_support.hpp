// What every fuzz entry point shares: a private scratch folder for parsers that
// read files, and the one way an entry point reports a broken invariant.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace sortcell::fuzz {

// A folder of this process under the temporary folder, made once, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  // Never destroyed, so the exit handler can still read it.
  static const std::filesystem::path* const dir = [] {
    std::error_code ec;
    auto* d = new std::filesystem::path(std::filesystem::temp_directory_path(ec) /
                                        ("sortcell-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d, ec);
    return d;
  }();
  static const bool cleanup = std::atexit([] {
                                std::error_code ignored;
                                std::filesystem::remove_all(*dir, ignored);
                              }) == 0;
  (void)cleanup;
  return *dir;
}

// Writes the input to scratch_dir()/name (replacing it) and returns the path.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size,
                                         const std::string& name) {
  const auto path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
inline bool is_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xE  ? 3
                          : (c >> 3) == 0x1E ? 4
                                             : 0;
    if (n == 0 || i + n > s.size()) return false;
    char32_t cp = n == 1 ? c : c & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    static constexpr char32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

// A property that must hold for every input: abort (a finding) when it does not.
inline void require(bool holds, std::string_view what, std::string_view detail = {}) {
  if (holds) return;
  // Strings, not %.*s: an empty string_view may hold a null pointer.
  std::fprintf(stderr, "fuzz invariant broken: %s\n%s\n", std::string(what).c_str(),
               std::string(detail).c_str());
  std::abort();
}

}  // namespace sortcell::fuzz
