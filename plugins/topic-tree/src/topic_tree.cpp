#include "topic_tree.hpp"

#include <algorithm>

namespace sortcell::topic_tree {

bool is_container(const SceneObject& object) { return object.category == "container"; }

std::string NodeStates::to_string() const {
  auto b = [](bool v) { return v ? "1" : "0"; };
  return std::string("Obj_name=") + b(obj_name) + " Obj_size=" + b(obj_size) +
         " Obj_colour=" + b(obj_colour) + " Obj_location=" + b(obj_location) +
         " Des_name=" + b(des_name) + " Des_location=" + b(des_location) + " object=" + b(object) +
         " destination=" + b(destination) + " topic=" + b(topic);
}

namespace {
bool generic(const std::string& name) { return name == "object"; }
}  // namespace

bool object_matches(const ObjectSpec& spec, const SceneObject& o) {
  if (is_container(o)) return false;
  if (spec.name && !generic(*spec.name) && *spec.name != o.name && *spec.name != o.category)
    return false;
  if (spec.colour && *spec.colour != o.colour) return false;
  if (spec.size && *spec.size != o.size_class) return false;
  return true;
}

int specificity(const ObjectSpec& spec, const SceneObject& o) {
  int score = 0;
  if (spec.name && !generic(*spec.name)) score += *spec.name == o.name ? 2 : 1;
  if (spec.colour) ++score;
  if (spec.size) ++score;
  return score;
}

std::vector<int> matching_objects(const ObjectSpec& spec, const SemanticMap& map) {
  std::vector<int> ids;
  for (const auto& o : map.objects)
    if (object_matches(spec, o)) ids.push_back(o.id);
  return ids;
}

int map_match(const ObjectSpec& spec, const SemanticMap& map) {
  return std::any_of(map.objects.begin(), map.objects.end(),
                     [&](const SceneObject& o) { return object_matches(spec, o); })
             ? 1
             : 0;
}

std::optional<SceneObject> resolve_destination(const DestinationSpec& spec, const SemanticMap& map,
                                               const CellGeometry* cell, bool* ambiguous) {
  if (ambiguous) *ambiguous = false;
  auto name_fits = [&](const SceneObject& c) {
    return !spec.name || *spec.name == "container" || *spec.name == c.name;
  };
  std::vector<const SceneObject*> candidates;
  for (const auto& o : map.objects)
    if (is_container(o) && name_fits(o) && (!spec.location || *spec.location == o.location))
      candidates.push_back(&o);
  if (spec.location) {
    if (!candidates.empty()) return *candidates.front();
    // "to the left" with no container mapped there: the cell's slot itself.
    const bool any_container = std::any_of(map.objects.begin(), map.objects.end(), is_container);
    if (!spec.name && !any_container && cell) {
      for (const auto& slot : cell->slots) {
        if (slot.location != *spec.location) continue;
        SceneObject place;
        place.category = "container";
        place.location = slot.location;
        place.pose.translation() = slot.position;
        return place;
      }
    }
    return std::nullopt;
  }
  if (!spec.name) return std::nullopt;
  if (candidates.size() == 1) return *candidates.front();
  if (candidates.size() > 1 && ambiguous) *ambiguous = true;
  return std::nullopt;
}

NodeStates node_states(const ObjectSpec& object, const DestinationSpec& destination,
                       const SemanticMap& map, const CellGeometry* cell) {
  NodeStates s;
  s.obj_name = object.name.has_value();
  s.obj_colour = object.colour.has_value();
  s.obj_size = object.size.has_value();
  s.obj_location = false;  // commands do not carry an object location yet
  s.des_name = destination.name.has_value();
  s.des_location = destination.location.has_value();
  s.object = s.obj_name && map_match(object, map) == 1;
  s.destination = resolve_destination(destination, map, cell, &s.destination_ambiguous).has_value();
  s.topic = s.object && s.destination;
  return s;
}

CoverageResult cover(const std::vector<Rule>& rules, const SemanticMap& map,
                     const CellGeometry* cell) {
  CoverageResult result;
  std::vector<std::optional<SceneObject>> destinations;
  for (const auto& rule : rules)
    destinations.push_back(resolve_destination(rule.destination, map, cell));

  std::vector<std::vector<int>> covered(rules.size());
  for (const auto& o : map.objects) {
    if (is_container(o)) continue;
    int best = -1, best_score = -1;
    for (std::size_t r = 0; r < rules.size(); ++r) {
      if (!destinations[r] || !object_matches(rules[r].object, o)) continue;
      const int score = specificity(rules[r].object, o);
      if (score >= best_score) best = static_cast<int>(r), best_score = score;  // later wins ties
    }
    if (best >= 0)
      covered[static_cast<std::size_t>(best)].push_back(o.id);
    else
      result.uncovered.push_back(o.id);
  }
  for (std::size_t r = 0; r < rules.size(); ++r) {
    if (!destinations[r]) continue;
    auto& ids = covered[r];
    const auto q = rules[r].object.quantity;
    if (q && *q >= 0 && ids.size() > static_cast<std::size_t>(*q)) {
      result.uncovered.insert(result.uncovered.end(), ids.begin() + *q, ids.end());
      ids.resize(static_cast<std::size_t>(*q));
    }
    result.coverage.push_back({rules[r], ids, *destinations[r]});
  }
  // Keep uncovered objects in map order.
  std::vector<int> order;
  for (const auto& o : map.objects)
    if (std::find(result.uncovered.begin(), result.uncovered.end(), o.id) != result.uncovered.end())
      order.push_back(o.id);
  result.uncovered = order;
  return result;
}

}  // namespace sortcell::topic_tree
