// Cache files (model views, descriptors, search grids): plain binary values, a key
// over what they were computed from, and a write that lands whole or not at all.
// Header-only, for the recognisers' caches in core and in plugins alike.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "sortcell/scene/atomic_file.hpp"

namespace sortcell::scene::cache {

// FNV-1a over everything a cached result depends on.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
};

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool get(std::istream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof v));
}

// A vector as its length and its elements.
template <class T>
void put_vector(std::ostream& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint32_t>(v.size()));
  out.write(reinterpret_cast<const char*>(v.data()),
            static_cast<std::streamsize>(v.size() * sizeof(T)));
}
// False when the stream ends early or the length exceeds `max`.
template <class T>
bool get_vector(std::istream& in, std::vector<T>& v, std::size_t max) {
  std::uint32_t n = 0;
  if (!get(in, n) || n > max) return false;
  v.resize(n);
  return static_cast<bool>(
      in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))));
}

// Writes through `write` into memory, then the whole to `file` at once
// (write_file_atomic): a reader never sees half a file. A cache that cannot be
// written is no error: the next start computes it again.
inline void write_file(const std::filesystem::path& file,
                       const std::function<void(std::ostream&)>& write) {
  std::ostringstream out;
  write(out);
  if (out) (void)write_file_atomic(file, out.str());
}

}  // namespace sortcell::scene::cache
