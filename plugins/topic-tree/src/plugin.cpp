// RuleMatcher `topic-tree`: the paper's rule base as a topic tree, map_match,
// the guidance base, and a rule base that survives restarts.
#include <spdlog/logger.h>

#include <algorithm>

#include "rule_store.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/understanding/guidance.hpp"
#include "topic_tree.hpp"

namespace sortcell::topic_tree {

namespace u = sortcell::understanding;

class TopicTreeMatcher final : public RuleMatcher {
 public:
  static ParamSpecs parameters() {
    return {
        param_path("lexicon_dir", std::nullopt,
                   "folder of en.yaml and zh.yaml (default: the installed lexicons)"),
        param_string("rules_file", "rules.yaml", "rule base file, relative to the state folder"),
        param_bool("persist", true, "keep the rule base in the state folder across restarts"),
        param_string("on_corrupt", "set_aside",
                     "an unreadable rule base: move it aside and start empty, or fail",
                     {"set_aside", "fail"}),
    };
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    const auto dir = p.has("lexicon_dir") && !p.get_path("lexicon_dir").empty()
                         ? p.get_path("lexicon_dir")
                         : u::default_lexicon_dir();
    auto loaded = u::Understanding::load(dir);
    if (!loaded) return loaded.error();
    understanding_ = std::move(*loaded);
    viewpoint_ = ctx.cell ? u::viewpoint_from_string(ctx.cell->viewpoint) : u::Viewpoint::Robot;
    if (!p.get_bool("persist") || ctx.state_dir.empty()) {
      log().info("the rule base is kept in memory only");
      return {};
    }
    file_ = ctx.state_dir / p.get_string("rules_file");
    if (!std::filesystem::exists(file_)) return {};
    auto rules = read_rules(file_);
    if (rules) {
      rules_ = std::move(*rules);
      log().info("read {} rule(s) from {}", rules_.size(), file_.string());
      return {};
    }
    if (from_newer_version(file_))
      return make_error(rules.message() + "\n(the file was left as it is: a newer sortcell wrote it)");
    if (p.get_string("on_corrupt") == "fail")
      return make_error(rules.message() + "\n(the file was left as it is; fix or remove it)");
    auto aside = set_aside(file_);
    if (!aside) return make_error(rules.message() + "\n" + aside.message());
    log().error("{}; it was moved to {} and the rule base starts empty", rules.message(),
                aside->string());
    return {};
  }

  Result<MatchResult> do_submit(const Command& command, const SemanticMap& map) override {
    MatchResult result;
    const u::Lexicon& lexicon = understanding_.lexicon(command.language);
    u::GuidanceInput g{u::GuidanceState::RulesWanted, &lexicon, viewpoint_, &map, command.object,
                       command.destination,           {},       {}};
    auto finish = [&](MatchResult::State state, u::GuidanceState guidance) {
      result.state = state;
      g.state = guidance;
      result.guidance = u::guidance(g);
      return result;
    };
    switch (command.intent) {
      case Intent::Sort:
        break;
      case Intent::Stop:
        return finish(MatchResult::State::NotACommand, u::GuidanceState::Stopping);
      case Intent::Status:
        return finish(MatchResult::State::NotACommand, u::GuidanceState::Status);
      case Intent::ListRules:
        result.guidance = list_rules(lexicon);
        return result;
      case Intent::ForgetRules: {
        const bool zh = lexicon.language() == "zh";
        if (auto status = do_forget(command.rule_index); !status) {
          result.guidance = zh ? "没有这条规则。" + list_rules(lexicon)
                               : "There is no such rule. " + list_rules(lexicon);
        } else if (command.rule_index) {
          result.guidance =
              zh ? "好的，我忘记了第" + std::to_string(*command.rule_index) + "条规则。"
                 : "All right, I forgot rule " + std::to_string(*command.rule_index) + ".";
        } else {
          result.guidance = zh ? "好的，我忘记了所有规则。" : "All right, I forgot all the rules.";
        }
        return result;
      }
      case Intent::Unknown:
        return finish(MatchResult::State::NotACommand, u::GuidanceState::NotUnderstood);
    }

    ObjectSpec object = command.object;
    if (object.quantity && *object.quantity == 0) object.quantity.reset();
    const bool table_empty = std::none_of(map.objects.begin(), map.objects.end(),
                                          [](const SceneObject& o) { return !is_container(o); });
    const NodeStates s = node_states(object, command.destination, map, context().cell);
    log().debug("'{}': {}", command.text, s.to_string());
    result.map_match = s.object ? 1 : 0;
    g.object_ids = matching_objects(object, map);

    const bool object_given = s.obj_name || s.obj_colour || s.obj_size;
    const bool destination_given = s.des_name || s.des_location;
    if (table_empty && object_given)
      return finish(MatchResult::State::NothingLeft, u::GuidanceState::NothingOnTable);
    if (!object_given && !destination_given)
      return finish(MatchResult::State::Incomplete, u::GuidanceState::RulesWanted);
    if (!object_given)
      return finish(MatchResult::State::Incomplete, s.destination
                                                        ? u::GuidanceState::ObjectMissing
                                                        : u::GuidanceState::DestinationNotInCell);
    if (g.object_ids.empty())
      return finish(MatchResult::State::ObjectNotInScene, u::GuidanceState::ObjectNotInScene);
    if (!destination_given)
      return finish(MatchResult::State::Incomplete, u::GuidanceState::DestinationMissing);
    if (s.destination_ambiguous)
      return finish(MatchResult::State::Incomplete, u::GuidanceState::AmbiguousDestination);
    if (!s.destination)
      return finish(MatchResult::State::DestinationNotInCell,
                    u::GuidanceState::DestinationNotInCell);

    // Valid: the rule joins the base (replacing one with the same object node).
    Rule rule;
    rule.object = object;
    rule.destination = command.destination;
    const auto resolved = resolve_destination(command.destination, map, context().cell);
    if (!rule.destination.location && resolved && !resolved->location.empty())
      rule.destination.location = resolved->location;  // "the box": the only box, wherever it is
    rule.text = command.text;
    rule.language = command.language;
    if (auto status = add_rule(rule); !status) return status.error();

    auto covered = cover(rules_, map, context().cell);
    result.coverage = covered.coverage;
    result.uncovered = covered.uncovered;
    for (const auto& c : covered.coverage)
      if (c.rule.id == rules_.back().id && !c.object_ids.empty()) g.object_ids = c.object_ids;
    g.container = *resolved;
    result.map_match = 1;
    return finish(MatchResult::State::Valid, u::GuidanceState::Accepted);
  }

  Result<MatchResult> do_match_all(const SemanticMap& map, const std::string& language) override {
    MatchResult result;
    const u::Lexicon& lexicon = understanding_.lexicon(language);
    auto covered = cover(rules_, map, context().cell);
    result.coverage = covered.coverage;
    result.uncovered = covered.uncovered;
    const bool any_covered = std::any_of(result.coverage.begin(), result.coverage.end(),
                                         [](const Coverage& c) { return !c.object_ids.empty(); });
    result.map_match = any_covered ? 1 : 0;
    u::GuidanceInput g{u::GuidanceState::Completed, &lexicon, viewpoint_, &map, {}, {}, {}, {}};
    if (!any_covered && result.uncovered.empty()) {
      result.state = MatchResult::State::NothingLeft;
    } else if (result.uncovered.empty()) {
      result.state = MatchResult::State::AllCovered;
      std::string text;
      for (const auto& c : result.coverage) {
        if (c.object_ids.empty()) continue;
        g.state = u::GuidanceState::Accepted;
        g.object_ids = c.object_ids;
        g.container = c.destination;
        text += (text.empty() ? "" : lexicon.language() == "zh" ? "" : " ") + u::guidance(g);
      }
      result.guidance = text;
      return result;
    } else {
      result.state = MatchResult::State::Uncovered;
      g.state = u::GuidanceState::Uncovered;
      g.object_ids = result.uncovered;
    }
    result.guidance = u::guidance(g);
    return result;
  }

  Result<std::string> do_describe(const SemanticMap& map, const std::string& language) override {
    u::GuidanceInput g{u::GuidanceState::Status,
                       &understanding_.lexicon(language),
                       viewpoint_,
                       &map,
                       {},
                       {},
                       {},
                       {}};
    return u::guidance(g);
  }

  Result<std::vector<Rule>> do_rules() override { return rules_; }

  Status do_forget(std::optional<int> id) override {
    std::vector<Rule> kept;
    if (id) {
      kept = rules_;
      const auto before = kept.size();
      std::erase_if(kept, [&](const Rule& r) { return r.id == *id; });
      if (kept.size() == before)
        return make_error("there is no rule " + std::to_string(*id) + " (the rule base has " +
                          std::to_string(rules_.size()) + ")");
    }
    return store(std::move(kept));
  }

 private:
  Status add_rule(Rule& rule) {
    std::vector<Rule> next = rules_;
    auto same_object = [&](const Rule& r) {
      return r.object.name == rule.object.name && r.object.colour == rule.object.colour &&
             r.object.size == rule.object.size;
    };
    std::erase_if(next, same_object);
    int id = 0;
    for (const auto& r : rules_) id = std::max(id, r.id);
    rule.id = id + 1;
    next.push_back(rule);
    return store(std::move(next));
  }

  // Writes first, so the base in memory never differs from the file.
  Status store(std::vector<Rule> rules) {
    if (!file_.empty()) {
      if (auto status = write_rules(file_, rules); !status) return status;
    }
    rules_ = std::move(rules);
    return {};
  }

  std::string list_rules(const u::Lexicon& lexicon) const {
    const bool zh = lexicon.language() == "zh";
    if (rules_.empty()) return zh ? "还没有规则。" : "There are no rules yet.";
    std::string text;
    for (const auto& r : rules_) {
      const std::string phrase = u::rule_phrase(r.object, r.destination, lexicon, viewpoint_);
      if (zh) {
        text += "规则" + std::to_string(r.id) + "：" + phrase + "。";
      } else {
        text += (text.empty() ? "" : " ") + std::string("Rule ") + std::to_string(r.id) + ": " +
                phrase + ".";
      }
    }
    return text;
  }

  u::Understanding understanding_;
  u::Viewpoint viewpoint_ = u::Viewpoint::Robot;
  std::filesystem::path file_;
  std::vector<Rule> rules_;
};

}  // namespace sortcell::topic_tree

SORTCELL_PLUGIN(sortcell::topic_tree::TopicTreeMatcher, sortcell::RuleMatcher, "topic-tree",
                "1.0.0",
                "rule base as a topic tree: map_match, guidance, persistent rules (en, zh)");
