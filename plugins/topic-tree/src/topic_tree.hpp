// The sorting topic tree of the rule base: the topic node (sorting), the
// intermediate nodes (object, destination) and the leaves (Obj_name, Obj_size,
// Obj_colour, Obj_location, Des_name, Des_location), each with a binary
// effective-state descriptor; map_match; coverage with overlap resolution.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sortcell/rule_matcher.hpp"
#include "sortcell/types.hpp"

namespace sortcell::topic_tree {

// The binary effective-state descriptors of one rule's nodes against a scene.
// A leaf is effective when the user gave (confirmed) that attribute; the object
// node when its leaves pick at least one object of the scene (map_match = 1);
// the destination node when they pick exactly one container of the cell.
struct NodeStates {
  bool obj_name = false, obj_size = false, obj_colour = false, obj_location = false;
  bool des_name = false, des_location = false;
  bool object = false, destination = false;
  bool topic = false;                  // sorting: both intermediate nodes effective
  bool destination_ambiguous = false;  // a name that several containers share, no location
  std::string to_string() const;       // "Obj_name=1 Obj_size=0 ... topic=0"
};

// Does the scene object satisfy every attribute the spec gives?
// A name matches the object's name or its category; "object" matches anything.
bool object_matches(const ObjectSpec& spec, const SceneObject& object);
// How specific the spec is for that object: a name 2 (a category 1), colour 1, size 1.
int specificity(const ObjectSpec& spec, const SceneObject& object);
// The paper's map_match: 1 when some object to sort satisfies the spec.
int map_match(const ObjectSpec& spec, const SemanticMap& map);
std::vector<int> matching_objects(const ObjectSpec& spec, const SemanticMap& map);

// The container a destination spec names: by location (and name), or by a name
// that only one container has; a cell slot when the map has no container there
// and no name was given. Empty when there is none (ambiguous tells why).
std::optional<SceneObject> resolve_destination(const DestinationSpec& spec, const SemanticMap& map,
                                               const CellGeometry* cell, bool* ambiguous = nullptr);

NodeStates node_states(const ObjectSpec& object, const DestinationSpec& destination,
                       const SemanticMap& map, const CellGeometry* cell);

// Every rule and the objects it covers now. An object several rules match goes
// to the most specific rule; between equally specific ones, to the later rule.
// A rule with a quantity n covers at most n objects (in map order).
struct CoverageResult {
  std::vector<Coverage> coverage;  // one per rule whose destination resolves, in rule order
  std::vector<int> uncovered;      // objects to sort that no rule covers
};
CoverageResult cover(const std::vector<Rule>& rules, const SemanticMap& map,
                     const CellGeometry* cell);

bool is_container(const SceneObject& object);

}  // namespace sortcell::topic_tree
