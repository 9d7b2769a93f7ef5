// The semantic-map XML reader. A map it accepts must survive a round trip:
// written back and read again, it holds the same objects.
#pragma once

#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace sortcell::fuzz {

inline int fuzz_one_semantic_map(const std::uint8_t* data, std::size_t size) {
  const std::string xml(as_text(data, size));
  auto map = scene::parse_semantic_map(xml, "fuzz.xml");
  if (!map) {
    require(map.message().rfind("fuzz.xml:", 0) == 0, "an error names the file", map.message());
    return 0;
  }
  const std::string written = scene::format_semantic_map(*map);
  auto again = scene::parse_semantic_map(written, "written.xml");
  require(again.ok(), "a map read back after writing", again.ok() ? written : again.message());
  require(again->objects.size() == map->objects.size(), "the round trip keeps every object",
          written);
  for (std::size_t i = 0; i < map->objects.size(); ++i) {
    const auto& a = map->objects[i];
    const auto& b = again->objects[i];
    require(a.id == b.id && a.name == b.name && a.category == b.category && a.extra == b.extra,
            "the round trip keeps each object's words", written);
  }
  return 0;
}

}  // namespace sortcell::fuzz
