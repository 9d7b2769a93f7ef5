// The rule base file: format, atomic writes, corrupt files; topic-tree states.
#include <doctest/doctest.h>

#include <fstream>

#include "rule_store.hpp"
#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/rule_matcher_contract.hpp"
#include "topic_tree.hpp"

namespace {

using namespace sortcell;
using namespace sortcell::conformance;

std::string params(const std::string& extra = {}) {
  return std::string("{lexicon_dir: \"") + SORTCELL_TEST_LEXICON_DIR + "\"" + extra + "}";
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("the rule file is human-readable, versioned and round-trips") {
  TestEnvironment env;
  Rule a;
  a.id = 1;
  a.object.name = "apple";
  a.object.colour = "red";
  a.object.quantity = kQuantityAll;
  a.destination = {std::string("basket"), std::string("left")};
  a.text = "Place all red apples in the left basket.";
  a.language = "en";
  Rule b;
  b.id = 3;
  b.object.name = "banana";
  b.object.quantity = 2;
  b.destination.location = "back";
  b.text = "把两个香蕉放到后面";
  b.language = "zh";
  const auto file = env.root() / "rules.yaml";
  REQUIRE(topic_tree::write_rules(file, {a, b}).ok());
  const std::string text = read(file);
  CHECK(text.find("version: 1") != std::string::npos);
  CHECK(text.find("location: left") != std::string::npos);
  auto back = topic_tree::read_rules(file);
  REQUIRE_MESSAGE(back.ok(), (back.ok() ? "" : back.message()));
  REQUIRE(back->size() == 2);
  CHECK((*back)[0].object.colour == std::string("red"));
  CHECK((*back)[0].object.quantity == kQuantityAll);
  CHECK((*back)[1].object.quantity == 2);
  CHECK((*back)[1].text == b.text);
  CHECK_FALSE((*back)[1].destination.name.has_value());
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(env.root()))
    files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("bad rule files are reported with file, line and column") {
  TestEnvironment env;
  const auto file = env.root() / "rules.yaml";
  write(file, "version: 2\nrules: []\n");
  auto r = topic_tree::read_rules(file);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find(file.string() + ":1:10: error: unsupported rule base version '2'") == 0);
  write(file,
        "version: 1\nrules:\n  - id: 1\n    object: {name: apple, size: huge}\n    destination: "
        "{location: left}\n");
  r = topic_tree::read_rules(file);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find(":4:") != std::string::npos);
  CHECK(r.message().find("'size' must be one of big, small") != std::string::npos);
  write(file,
        "version: 1\nrules: [ {id: 1, object: {name: apple}, destination: {location: up}} ]\n");
  CHECK_FALSE(topic_tree::read_rules(file).ok());
  write(file, "version: 1\nrules: {{{\n");
  CHECK_FALSE(topic_tree::read_rules(file).ok());
}

TEST_CASE("a corrupt rule base is reported and set aside, never silently replaced") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  const auto file = env.context().state_dir / "rules.yaml";
  const std::string corrupt = "version: 1\nrules: [ {id: oops} \n";
  write(file, corrupt);
  {
    auto m = configured<RuleMatcher>(*lib, env, params());
    CHECK(m->rules()->empty());
    CHECK(read(file.string() + ".corrupt-1") == corrupt);
    CHECK(env.log_text().find("moved to") != std::string::npos);
    // The new base is written to a fresh file; the corrupt copy stays.
    REQUIRE(m->submit(sort_command("apple", "red", "left"), paper_scene()).ok());
    CHECK(std::filesystem::exists(file));
    CHECK(read(file.string() + ".corrupt-1") == corrupt);
  }
  // on_corrupt: fail refuses to start and leaves the file untouched.
  write(file, corrupt);
  auto created = lib->create<RuleMatcher>();
  REQUIRE(created.ok());
  auto checked = check_params(*lib, params(", on_corrupt: fail"));
  REQUIRE(checked.ok());
  auto status = (*created)->configure(env.context(), checked.params);
  REQUIRE_FALSE(status.ok());
  CHECK(status.message().find(file.string()) != std::string::npos);
  CHECK(read(file) == corrupt);
}

TEST_CASE("node states of the topic tree") {
  const SemanticMap scene = paper_scene();
  CellGeometry cell;
  cell.slots = {{"left", {0.35, 0.65, 0}}, {"right", {0.35, -0.65, 0}}, {"back", {-0.45, 0, 0}}};
  ObjectSpec red_apples{std::string("apple"), std::string("red"), std::nullopt, kQuantityAll};
  auto s = topic_tree::node_states(red_apples, {std::string("basket"), std::string("left")}, scene,
                                   &cell);
  CHECK(s.topic);
  CHECK(s.to_string() ==
        "Obj_name=1 Obj_size=0 Obj_colour=1 Obj_location=0 Des_name=1 Des_location=1 object=1 "
        "destination=1 topic=1");
  s = topic_tree::node_states({std::string("fruit"), {}, {}, {}}, {}, scene, &cell);
  CHECK(s.object);
  CHECK_FALSE(s.destination);
  CHECK_FALSE(s.topic);
  // A basket named without a location: two of them stand in the cell.
  s = topic_tree::node_states(red_apples, {std::string("basket"), std::nullopt}, scene, &cell);
  CHECK(s.destination_ambiguous);
  CHECK_FALSE(s.destination);
  // A slot with no container: usable by location alone when the map has no containers.
  SemanticMap bare;
  bare.objects.push_back(fruit(1, "apple", "red"));
  s = topic_tree::node_states(red_apples, {std::nullopt, std::string("back")}, bare, &cell);
  CHECK(s.destination);
  // map_match counts categories and sizes.
  CHECK(topic_tree::map_match({std::string("fruit"), {}, {}, {}}, scene) == 1);
  CHECK(topic_tree::map_match({std::string("banana"), {}, {}, {}}, scene) == 0);
  CHECK(topic_tree::map_match({std::string("apple"), {}, std::string("big"), {}}, scene) == 0);
  CHECK(topic_tree::map_match({std::string("object"), std::string("green"), {}, {}}, scene) == 1);
}

TEST_CASE("a rule with a quantity covers at most that many objects") {
  Rule two;
  two.id = 1;
  two.object = {std::string("apple"), std::string("red"), std::nullopt, 2};
  two.destination.location = "left";
  auto covered = topic_tree::cover({two}, paper_scene(), nullptr);
  REQUIRE(covered.coverage.size() == 1);
  CHECK(covered.coverage.front().object_ids == std::vector<int>{1, 2});
  CHECK(covered.uncovered == std::vector<int>{3, 4, 5});
}
