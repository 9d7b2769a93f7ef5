// The behavioural contract of a RuleMatcher. Use it beside plugin_contract.hpp:
//
//   struct Traits {
//     using Interface = sortcell::RuleMatcher;
//     static std::string library();        // the plugin file
//     static std::string valid_params();   // YAML that configures it with persistence on
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_rule_matcher_contract, Traits);
//
// Commands are given as understood Commands (English), maps are built here: the
// paper's scene of three red apples, two green apples, and baskets left and right.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/rule_matcher.hpp"

namespace sortcell::conformance {

inline SceneObject fruit(int id, const std::string& name, const std::string& colour, double x = 0.5,
                         double y = 0.0) {
  SceneObject o;
  o.id = id;
  o.category = "fruit";
  o.name = name;
  o.colour = colour;
  o.pose.translation() = Eigen::Vector3d(x, y, 0.04);
  o.extents = Eigen::Vector3d(0.08, 0.08, 0.07);
  o.confidence = 0.9;
  return o;
}

inline SceneObject container(int id, const std::string& name, const std::string& location) {
  SceneObject o;
  o.id = id;
  o.category = "container";
  o.name = name;
  o.location = location;
  o.pose.translation() = Eigen::Vector3d(0.35, location == "left" ? 0.65 : -0.65, 0.0);
  return o;
}

// Three red apples (ids 1-3), two green apples (4, 5), baskets left (6) and right (7).
inline SemanticMap paper_scene(bool with_red = true, bool with_green = true) {
  SemanticMap map;
  if (with_red)
    for (int id = 1; id <= 3; ++id)
      map.objects.push_back(fruit(id, "apple", "red", 0.4, -0.2 + 0.1 * id));
  if (with_green)
    for (int id = 4; id <= 5; ++id)
      map.objects.push_back(fruit(id, "apple", "green", 0.6, -0.5 + 0.1 * id));
  map.objects.push_back(container(6, "basket", "left"));
  map.objects.push_back(container(7, "basket", "right"));
  return map;
}

inline Command sort_command(std::optional<std::string> name, std::optional<std::string> colour,
                            std::optional<std::string> location,
                            std::optional<std::string> destination = std::string("basket")) {
  Command c;
  c.intent = Intent::Sort;
  c.object.name = std::move(name);
  c.object.colour = std::move(colour);
  c.object.quantity = kQuantityAll;
  c.destination.name = location || destination ? destination : std::nullopt;
  c.destination.location = std::move(location);
  c.complete = c.object.name && c.destination.location;
  c.language = "en";
  c.text = "contract command";
  return c;
}

inline bool covers(const MatchResult& r, int object_id, const std::string& location) {
  return std::any_of(r.coverage.begin(), r.coverage.end(), [&](const Coverage& c) {
    return c.destination.location == location &&
           std::find(c.object_ids.begin(), c.object_ids.end(), object_id) != c.object_ids.end();
  });
}

}  // namespace sortcell::conformance

TEST_CASE_TEMPLATE_DEFINE("rule matcher contract", Traits, sortcell_rule_matcher_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  using I = typename Traits::Interface;
  using State = MatchResult::State;
  auto lib = open_library(Traits::library());

  SUBCASE("a complete rule whose objects are on the table is valid and covers them") {
    TestEnvironment env;
    auto m = configured<I>(*lib, env, Traits::valid_params());
    auto r = m->submit(sort_command("apple", "red", "left"), paper_scene());
    REQUIRE(r.ok());
    CHECK(r->state == State::Valid);
    CHECK(r->map_match == 1);
    CHECK_FALSE(r->guidance.empty());
    for (int id = 1; id <= 3; ++id) CHECK(covers(*r, id, "left"));
    CHECK_FALSE(covers(*r, 4, "left"));
    auto rules = m->rules();
    REQUIRE(rules.ok());
    CHECK(rules->size() == 1);
  }

  SUBCASE("incomplete and unmatched rules are refused with guidance and not stored") {
    TestEnvironment env;
    auto m = configured<I>(*lib, env, Traits::valid_params());
    const SemanticMap scene = paper_scene();
    auto no_destination =
        m->submit(sort_command("fruit", std::nullopt, std::nullopt, std::nullopt), scene);
    REQUIRE(no_destination.ok());
    CHECK(no_destination->state == State::Incomplete);
    CHECK_FALSE(no_destination->guidance.empty());
    auto absent = m->submit(sort_command("banana", std::nullopt, "left"), scene);
    REQUIRE(absent.ok());
    CHECK(absent->state == State::ObjectNotInScene);
    CHECK(absent->map_match == 0);
    CHECK_FALSE(absent->guidance.empty());
    auto nowhere = m->submit(sort_command("apple", "red", "back"), scene);
    REQUIRE(nowhere.ok());
    CHECK(nowhere->state == State::DestinationNotInCell);
    CHECK_FALSE(nowhere->guidance.empty());
    Command stop;
    stop.intent = Intent::Stop;
    auto not_sort = m->submit(stop, scene);
    REQUIRE(not_sort.ok());
    CHECK(not_sort->state == State::NotACommand);
    auto rules = m->rules();
    REQUIRE(rules.ok());
    CHECK(rules->empty());
  }

  SUBCASE("match_all reports coverage, what is left, and when nothing is left") {
    TestEnvironment env;
    auto m = configured<I>(*lib, env, Traits::valid_params());
    REQUIRE(m->submit(sort_command("apple", "red", "left"), paper_scene()).ok());
    auto some = m->match_all(paper_scene(), "en");
    REQUIRE(some.ok());
    CHECK(some->state == State::Uncovered);
    CHECK(some->uncovered == std::vector<int>{4, 5});
    auto only_green = m->match_all(paper_scene(false, true), "en");
    REQUIRE(only_green.ok());
    CHECK(only_green->map_match == 0);
    CHECK(only_green->state == State::Uncovered);
    CHECK_FALSE(only_green->guidance.empty());
    auto covered = m->match_all(paper_scene(true, false), "en");
    REQUIRE(covered.ok());
    CHECK(covered->state == State::AllCovered);
    auto empty = m->match_all(paper_scene(false, false), "en");
    REQUIRE(empty.ok());
    CHECK(empty->state == State::NothingLeft);
    CHECK_FALSE(empty->guidance.empty());
  }

  SUBCASE("overlapping rules: the more specific wins, between equals the later") {
    TestEnvironment env;
    auto m = configured<I>(*lib, env, Traits::valid_params());
    const SemanticMap scene = paper_scene();
    REQUIRE(m->submit(sort_command("apple", std::nullopt, "right"), scene).ok());
    REQUIRE(m->submit(sort_command("apple", "red", "left"), scene).ok());
    auto r = m->match_all(scene, "en");
    REQUIRE(r.ok());
    CHECK(covers(*r, 1, "left"));   // red apple: "red apples" is more specific
    CHECK(covers(*r, 4, "right"));  // green apple: only "apples" matches
    REQUIRE(m->submit(sort_command("fruit", std::nullopt, "left"), scene).ok());
    REQUIRE(m->submit(sort_command("apple", "green", "left"), scene).ok());
    REQUIRE(m->submit(sort_command("apple", "green", "right"), scene).ok());  // replaces
    r = m->match_all(scene, "en");
    REQUIRE(r.ok());
    CHECK(covers(*r, 4, "right"));
  }

  SUBCASE("rules survive a restart and can be forgotten") {
    TestEnvironment env;
    {
      auto m = configured<I>(*lib, env, Traits::valid_params());
      REQUIRE(m->submit(sort_command("apple", "red", "left"), paper_scene()).ok());
      REQUIRE(m->submit(sort_command("apple", "green", "right"), paper_scene()).ok());
      m->shutdown();
    }
    auto m = configured<I>(*lib, env, Traits::valid_params());
    auto rules = m->rules();
    REQUIRE(rules.ok());
    REQUIRE(rules->size() == 2);
    auto r = m->match_all(paper_scene(), "en");
    REQUIRE(r.ok());
    CHECK(r->state == State::AllCovered);
    CHECK_FALSE(m->forget(12345).ok());
    CHECK(m->forget(rules->front().id).ok());
    CHECK(m->rules()->size() == 1);
    CHECK(m->forget(std::nullopt).ok());
    CHECK(m->rules()->empty());
  }

  SUBCASE("odd input gives results, not exceptions") {
    TestEnvironment env;
    auto m = configured<I>(*lib, env, Traits::valid_params());
    CHECK(m->submit(Command{}, SemanticMap{}).ok());
    CHECK(m->submit(sort_command(std::nullopt, std::nullopt, std::nullopt, std::nullopt),
                    SemanticMap{})
              .ok());
    CHECK(m->match_all(SemanticMap{}, "xx").ok());
    CHECK(m->describe(paper_scene(), "zh").ok());
  }
}
