// The paper's dialogue (WUSTER fruit sorting) against hand-written semantic maps,
// in English and Chinese: text -> Understanding -> the real topic-tree plugin.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/rule_matcher_contract.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace {

using namespace sortcell;
using namespace sortcell::conformance;
using State = MatchResult::State;

const understanding::Understanding& words() {
  static const understanding::Understanding u = [] {
    auto loaded = understanding::Understanding::load(SORTCELL_TEST_LEXICON_DIR);
    REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? "" : loaded.message()));
    return std::move(*loaded);
  }();
  return u;
}

std::string params() { return std::string("{lexicon_dir: \"") + SORTCELL_TEST_LEXICON_DIR + "\"}"; }

struct Turns {
  const char* sort_fruit;
  const char* red_rule;
  const char* green_rule;
  const char* scene_guidance;
  const char* red_accepted;
  const char* green_left;
  const char* completed;
};

void run_dialogue(const Turns& t) {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto matcher = configured<RuleMatcher>(*lib, env, params());

  // "Sort fruit." -> incomplete: the guidance names the scene.
  auto r = matcher->submit(words().understand(t.sort_fruit), paper_scene());
  REQUIRE(r.ok());
  CHECK(r->state == State::Incomplete);
  CHECK(r->guidance == t.scene_guidance);

  // "Place all red apples in the left basket." -> valid, map_match = 1.
  r = matcher->submit(words().understand(t.red_rule), paper_scene());
  REQUIRE(r.ok());
  CHECK(r->state == State::Valid);
  CHECK(r->map_match == 1);
  CHECK(r->guidance == t.red_accepted);
  for (int id = 1; id <= 3; ++id) CHECK(covers(*r, id, "left"));

  // The red apples are sorted: the rule gives map_match = 0; guidance asks for the green ones.
  r = matcher->match_all(paper_scene(false, true), words().understand(t.red_rule).language);
  REQUIRE(r.ok());
  CHECK(r->map_match == 0);
  CHECK(r->state == State::Uncovered);
  CHECK(r->uncovered == std::vector<int>{4, 5});
  CHECK(r->guidance == t.green_left);

  // "Put all green apples in the right basket." -> valid.
  r = matcher->submit(words().understand(t.green_rule), paper_scene(false, true));
  REQUIRE(r.ok());
  CHECK(r->state == State::Valid);
  CHECK(r->map_match == 1);
  CHECK(covers(*r, 4, "right"));
  CHECK(covers(*r, 5, "right"));

  // Everything sorted: "Sorting is completed."
  r = matcher->match_all(paper_scene(false, false), words().understand(t.green_rule).language);
  REQUIRE(r.ok());
  CHECK(r->state == State::NothingLeft);
  CHECK(r->guidance == t.completed);
  matcher->shutdown();

  // Demonstration scene 3: a new batch after a restart, sorted under the rules already given.
  auto again = configured<RuleMatcher>(*lib, env, params());
  r = again->match_all(paper_scene(), "en");
  REQUIRE(r.ok());
  CHECK(r->state == State::AllCovered);
  CHECK(r->uncovered.empty());
  for (int id = 1; id <= 3; ++id) CHECK(covers(*r, id, "left"));
  for (int id = 4; id <= 5; ++id) CHECK(covers(*r, id, "right"));
}

}  // namespace

TEST_CASE("the paper's dialogue in English") {
  run_dialogue({"Sort fruit.", "Place all red apples in the left basket.",
                "Put all green apples in the right basket.",
                "Here are three red apples, two green apples, and two baskets to the left and "
                "right, please give the rules.",
                "All right, I will put three red apples in the left basket.",
                "Here are still two green apples, in which basket should they be placed?",
                "Sorting is completed."});
}

TEST_CASE("the paper's dialogue in Chinese") {
  run_dialogue({"分拣水果。", "把所有红苹果放到左边的篮子里。", "将所有绿苹果放进右边的篮子里。",
                "这里有三个红苹果、两个绿苹果，以及左边和右边的两个篮子，请给出规则。",
                "好的，我会把三个红苹果放到左边的篮子里。",
                "这里还有两个绿苹果，应该放到哪个篮子里？", "分拣完成。"});
}

TEST_CASE("the operator's viewpoint swaps left and right in commands and guidance") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  env.cell().viewpoint = "operator";
  auto matcher = configured<RuleMatcher>(*lib, env, params());
  // The operator's left is the robot's right.
  const Command c = words().understand("Put all red apples in the left basket.", "auto",
                                       understanding::Viewpoint::Operator);
  REQUIRE(c.destination.location == std::string("right"));
  auto r = matcher->submit(c, paper_scene());
  REQUIRE(r.ok());
  CHECK(covers(*r, 1, "right"));
  CHECK(r->guidance == "All right, I will put three red apples in the left basket.");
}

TEST_CASE("bad input gets an unknown intent or an incomplete rule, with guidance") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto matcher = configured<RuleMatcher>(*lib, env, params());
  std::string garbage;
  for (int i = 0; i < 3000; ++i) garbage += static_cast<char>((i * 7919) % 256);
  const std::vector<std::string> inputs{"", std::string(10000, 'x'), garbage,
                                        "put the 苹果 in the 左边 basket", "flibber the grobnak"};
  for (const auto& text : inputs) {
    const Command c = words().understand(text);
    auto r = matcher->submit(c, paper_scene());
    REQUIRE(r.ok());
    CHECK((r->state == State::NotACommand || r->state == State::Incomplete ||
           r->state == State::Valid || r->state == State::ObjectNotInScene));
    CHECK_FALSE(r->guidance.empty());
  }
  // Unknown intent: says so and describes the scene.
  auto r = matcher->submit(words().understand("flibber grobnak wug"), paper_scene());
  REQUIRE(r.ok());
  CHECK(r->state == State::NotACommand);
  CHECK(r->guidance.find("did not understand") != std::string::npos);
  CHECK(r->guidance.find("three red apples") != std::string::npos);
  // An unknown noun becomes an object the scene does not hold.
  r = matcher->submit(words().understand("put the grobnak in the left basket"), paper_scene());
  REQUIRE(r.ok());
  CHECK(r->state == State::ObjectNotInScene);
  CHECK(r->guidance.rfind("There are no grobnaks here.", 0) == 0);
  // Mixed languages: each word is read with its own lexicon.
  r = matcher->submit(words().understand("put the 红苹果 in the 左边 basket"), paper_scene());
  REQUIRE(r.ok());
  CHECK(r->state == State::Valid);
  CHECK(covers(*r, 1, "left"));
}

TEST_CASE("rule base commands: list and forget by voice") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto matcher = configured<RuleMatcher>(*lib, env, params());
  REQUIRE(
      matcher->submit(words().understand("Place all red apples in the left basket."), paper_scene())
          .ok());
  REQUIRE(matcher->submit(words().understand("green apples to the right"), paper_scene()).ok());
  auto listed = matcher->submit(words().understand("what are the rules?"), paper_scene());
  REQUIRE(listed.ok());
  CHECK(
      listed->guidance ==
      "Rule 1: put all red apples in the left basket. Rule 2: put all green apples to the right.");
  auto zh = matcher->submit(words().understand("有哪些规则"), paper_scene());
  REQUIRE(zh.ok());
  CHECK(zh->guidance == "规则1：把所有红苹果放到左边的篮子里。规则2：把所有绿苹果放到右边。");
  auto forget = matcher->submit(words().understand("forget rule 1"), paper_scene());
  REQUIRE(forget.ok());
  CHECK(forget->guidance == "All right, I forgot rule 1.");
  REQUIRE(matcher->rules()->size() == 1);
  CHECK(matcher->rules()->front().id == 2);
  forget = matcher->submit(words().understand("忘记所有规则"), paper_scene());
  REQUIRE(forget.ok());
  CHECK(matcher->rules()->empty());
}
