#include "recognition_support.hpp"

#include <algorithm>
#include <cstdio>

#include "sortcell/scene/world.hpp"

namespace sortcell::cli {

Result<std::vector<WorldDestination>> cell_containers(kernel::Cell& cell) {
  if (World* world = cell.world()) return world->destinations();
  scene::WorldSpec spec = scene::default_world_spec();
  if (!cell.config().world.empty()) {
    auto read = scene::read_world_spec(cell.config().world);
    if (!read) return read.error();
    spec = *read;
  }
  // A cell without the default slots (a bare camera, the milk scene) has no containers.
  std::erase_if(spec.destinations, [&](const scene::WorldDestinationSpec& d) {
    const auto& slots = cell.geometry().slots;
    return std::none_of(slots.begin(), slots.end(),
                        [&](const DestinationSlot& s) { return s.location == d.location; });
  });
  return scene::place_destinations(spec, cell.geometry());
}

void add_containers(SemanticMap& map, const std::vector<WorldDestination>& containers) {
  int id = 0;
  for (const auto& o : map.objects) id = std::max(id, o.id);
  for (const auto& c : containers) {
    SceneObject o;
    o.id = ++id;
    o.category = "container";
    o.name = c.name;
    o.location = c.location;
    o.pose.translation() = c.position;
    o.confidence = 1.0;
    map.objects.push_back(std::move(o));
  }
}

std::string timings_json(const std::vector<std::pair<std::string, double>>& stage_ms,
                         double total_ms) {
  std::string out = "{";
  char buf[64];
  for (const auto& [stage, ms] : stage_ms) {
    std::snprintf(buf, sizeof buf, "%.3f", ms);
    out += "\"" + stage + "\": " + buf + ", ";
  }
  std::snprintf(buf, sizeof buf, "%.3f", total_ms);
  return out + "\"total\": " + buf + "}";
}

}  // namespace sortcell::cli
