#include "sortcell/kernel/containers.hpp"

#include <algorithm>

#include "sortcell/scene/world.hpp"

namespace sortcell::kernel {

Result<std::vector<WorldDestination>> cell_containers(Cell& cell) {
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

}  // namespace sortcell::kernel
