// Intention interpretation: the objects a valid rule covers, the semantic map
// and the cell's geometry -> the passing points of one pick-and-place per object,
// checked for reachability before any program is written.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sortcell/program/safety.hpp"
#include "sortcell/result.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::program {

struct IntentionOptions {
  double approach_distance = 0.10;  // m: approach and leave this far above grasp and release
  double finger_length = 0.04;      // m: deepest the fingers reach below an object's top
  double table_clearance = 0.01;    // m: the tool point stays this far above the table
  double release_clearance = 0.03;  // m: the object's bottom above the container's rim at release
  double gripper_opening = 0.14;    // m: the widest object the fingers close around
  double container_height = 0.10;   // m: a container's height when the map gives none
  double speed = 0.2;               // m/s: Cartesian speed of the program's straight moves
};

// Reads the options from a YAML map (keys as the field names); every problem
// reported as FILE:LINE:COL: error: message. A null node gives the defaults.
Result<IntentionOptions> read_intention_options(const YAML::Node& node, const std::string& file);
// The same from a whole cell config document (its session.intention, when there is one).
Result<IntentionOptions> read_cell_intention_options(const YAML::Node& config_root,
                                                     const std::string& file);

// One PickPlaceTask per covered object, in rule order. Errors say what is out
// of reach in words: "the left basket at (1.60, 0.60, 0.10) is out of reach", or
// that the gripper would have to reach down into a destination's box (`limits`).
Result<Intention> interpret(const std::vector<Coverage>& coverage, const SemanticMap& map,
                            const CellGeometry& cell, const Kinematics& arm,
                            const IntentionOptions& options = {}, const MotionLimits& limits = {});

// What of `coverage` can run: a rule whose destination cannot be reached is dropped,
// and each covered object that interpret() refuses on its own is left out, so one
// fruit at an awkward spot does not hold up the others (its rule stays).
struct Runnable {
  std::vector<Coverage> coverage;    // the rules with the objects that can be sorted
  std::vector<int> left_out;         // ids of the objects that cannot
  std::vector<std::string> reasons;  // why (destinations and objects), each said once
  std::vector<int> dropped_rules;    // ids of rules whose destination cannot be reached
};
Runnable runnable(const std::vector<Coverage>& coverage, const SemanticMap& map,
                  const CellGeometry& cell, const Kinematics& arm,
                  const IntentionOptions& options = {}, const MotionLimits& limits = {});

// "big red apple", "left basket": how objects are named in programs and messages.
std::string describe_object(const SceneObject& object);

}  // namespace sortcell::program
