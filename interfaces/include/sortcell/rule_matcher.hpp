#pragma once

#include <string>
#include <vector>

#include "sortcell/plugin.hpp"

namespace sortcell {

// A rule of the rule base: the frame's State (attributes) and Solution (destination).
struct Rule {
  int id = 0;
  ObjectSpec object;
  DestinationSpec destination;
  std::string text;      // what the user said
  std::string language;
};

// The objects of the map that one rule covers, and where they go.
struct Coverage {
  Rule rule;
  std::vector<int> object_ids;   // SceneObject ids of the map
  SceneObject destination;       // the container (or slot) of the map
};

struct MatchResult {
  // The command's state: valid (added or already known), incomplete, not matched.
  enum class State {
    Valid,              // the command became a rule and covers objects
    Incomplete,         // object or destination missing
    ObjectNotInScene,
    DestinationNotInCell,
    NothingLeft,        // the table holds nothing to sort
    AllCovered,         // match_all: every object on the table is covered
    Uncovered,          // match_all: some objects no rule covers
    NotACommand,        // intent other than sort
  };
  State state = State::NotACommand;
  int map_match = 0;                 // 1 when the command matched the map
  std::vector<Coverage> coverage;    // every valid rule and what it covers now
  std::vector<int> uncovered;        // object ids no rule covers
  std::string guidance;              // what to say, in the command's language
};
const char* to_string(MatchResult::State state);

// Rule base + understood command + semantic map -> rule states, guidance, coverage.
class RuleMatcher : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.RuleMatcher";
  static constexpr std::uint32_t kInterfaceVersion = 1;
  ~RuleMatcher() override;

  // Matches a command; a valid sort rule joins the (persistent) rule base.
  Result<MatchResult> submit(const Command& command, const SemanticMap& map) {
    return guarded("submit", [&] { return do_submit(command, map); });
  }
  // Matches the map against every rule of the rule base.
  Result<MatchResult> match_all(const SemanticMap& map, const std::string& language) {
    return guarded("match_all", [&] { return do_match_all(map, language); });
  }
  // What the scene holds, in words ("Here are three red apples, ...").
  Result<std::string> describe(const SemanticMap& map, const std::string& language) {
    return guarded("describe", [&] { return do_describe(map, language); });
  }
  Result<std::vector<Rule>> rules() {
    return guarded("rules", [&] { return do_rules(); });
  }
  // Forgets one rule by id, or all of them when id is nullopt.
  Status forget(std::optional<int> id) {
    return guarded("forget", [&] { return do_forget(id); });
  }

 protected:
  virtual Result<MatchResult> do_submit(const Command& command, const SemanticMap& map) = 0;
  virtual Result<MatchResult> do_match_all(const SemanticMap& map, const std::string& language) = 0;
  virtual Result<std::string> do_describe(const SemanticMap& map, const std::string& language) = 0;
  virtual Result<std::vector<Rule>> do_rules() = 0;
  virtual Status do_forget(std::optional<int> id) = 0;
};

}  // namespace sortcell
