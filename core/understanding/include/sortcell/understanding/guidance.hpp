// The guidance base: one dialogue generating function per node-state set of
// the sorting topic tree. Each says, in the user's language, what the scene
// holds and what is missing ("Here are three red apples, two green apples, and
// two baskets to the left and right, please give the rules.").
#pragma once

#include <string>
#include <vector>

#include "sortcell/types.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::understanding {

// The node-state sets that have a dialogue generating function.
enum class GuidanceState {
  RulesWanted,           // nothing usable given: describe the scene, ask for rules
  NotUnderstood,         // not a command of this cell: say so, describe, ask for rules
  DestinationMissing,    // object known, destination (location) not
  ObjectMissing,         // destination known, object not
  ObjectNotInScene,      // no object of the scene satisfies the object node
  DestinationNotInCell,  // no container of the cell satisfies the destination node
  AmbiguousDestination,  // a container name without location, several of them stand in the cell
  Accepted,              // a valid rule: what it covers now
  Uncovered,             // objects left that no rule covers ("Here are still ...")
  Completed,             // nothing left to sort: "Sorting is completed."
  NothingOnTable,        // a rule was given, but the table is empty
  Stopping,              // stop intent
  Status,                // what the scene holds
};

// Objects of the map grouped by what a person would call them.
struct ObjectGroup {
  std::string name, colour, size;  // canonical English values (empty when unknown)
  int count = 0;
};
// Non-container objects grouped by (size, colour, name), in order of first appearance.
std::vector<ObjectGroup> group_objects(const std::vector<SceneObject>& objects);

struct GuidanceInput {
  GuidanceState state = GuidanceState::RulesWanted;
  const Lexicon* lexicon = nullptr;  // of the user's language: the words to say
  Viewpoint viewpoint = Viewpoint::Robot;
  const SemanticMap* map = nullptr;  // the scene (never null when describing)
  ObjectSpec object;                 // the command's object node
  DestinationSpec destination;       // the command's destination node
  std::vector<int> object_ids;       // the objects the state is about (covered, uncovered,
                                     // matching the object node)
  SceneObject container;             // Accepted: where they go
};

// Dispatches to the state's dialogue generating function.
std::string guidance(const GuidanceInput& input);

// Building blocks, public for the session and tests.
// "Here are three red apples, two green apples, and two baskets to the left and right"
std::string describe_scene(const SemanticMap& map, const Lexicon& lexicon,
                           Viewpoint viewpoint = Viewpoint::Robot);
// "three red apples", "a big banana", "三个红苹果"
std::string group_phrase(const ObjectGroup& group, const Lexicon& lexicon);
// The object node in words: "all red apples", "fruit", "所有红苹果"
std::string object_phrase(const ObjectSpec& spec, const Lexicon& lexicon);
// "the left basket", "the basket at the back", "the left", "左边的篮子"
std::string destination_phrase(const DestinationSpec& spec, const Lexicon& lexicon,
                               Viewpoint viewpoint = Viewpoint::Robot);
// "three", "two" / "三", "两"; digits above twenty in English, above 99 in Chinese
std::string number_words(int n, const std::string& language);
// "a, b, and c" / "a、b和c"
std::string join_list(const std::vector<std::string>& items, const std::string& language);
// A rule in words: "put all red apples in the left basket"
std::string rule_phrase(const ObjectSpec& object, const DestinationSpec& destination,
                        const Lexicon& lexicon, Viewpoint viewpoint = Viewpoint::Robot);

}  // namespace sortcell::understanding
