// The guidance base: every state's dialogue generating function, en and zh.
#include "helpers.hpp"
#include "sortcell/understanding/guidance.hpp"

using namespace sortcell;
using namespace sortcell::understanding;
using sortcell::understanding::test::nlu;

namespace {

SceneObject object(int id, std::string category, std::string name, std::string colour = {},
                   std::string location = {}, std::string size = {}) {
  SceneObject o;
  o.id = id;
  o.category = std::move(category);
  o.name = std::move(name);
  o.colour = std::move(colour);
  o.location = std::move(location);
  o.size_class = std::move(size);
  return o;
}

SemanticMap paper_scene() {
  SemanticMap map;
  for (int id = 1; id <= 3; ++id) map.objects.push_back(object(id, "fruit", "apple", "red"));
  for (int id = 4; id <= 5; ++id) map.objects.push_back(object(id, "fruit", "apple", "green"));
  map.objects.push_back(object(6, "container", "basket", {}, "left"));
  map.objects.push_back(object(7, "container", "basket", {}, "right"));
  return map;
}

std::string say(GuidanceState state, const std::string& language, const SemanticMap& map,
                std::vector<int> ids = {}, ObjectSpec spec = {}, DestinationSpec destination = {},
                SceneObject container = {}, Viewpoint vp = Viewpoint::Robot) {
  GuidanceInput in{state,          &nlu().lexicon(language), vp,
                   &map,           std::move(spec),          std::move(destination),
                   std::move(ids), std::move(container)};
  return guidance(in);
}

}  // namespace

TEST_CASE("lists, counts and plurals read well") {
  CHECK(join_list({"a"}, "en") == "a");
  CHECK(join_list({"a", "b"}, "en") == "a and b");
  CHECK(join_list({"a", "b", "c"}, "en") == "a, b, and c");
  CHECK(join_list({"甲", "乙", "丙"}, "zh") == "甲、乙和丙");
  CHECK(number_words(2, "en") == "two");
  CHECK(number_words(25, "en") == "25");
  CHECK(number_words(2, "zh") == "两");
  CHECK(number_words(12, "zh") == "十二");
  CHECK(number_words(21, "zh") == "二十一");
  const Lexicon& en = nlu().lexicon("en");
  CHECK(group_phrase({"apple", "red", "", 1}, en) == "a red apple");
  CHECK(group_phrase({"orange", "", "", 1}, en) == "an orange");
  CHECK(group_phrase({"strawberry", "", "big", 2}, en) == "two big strawberries");
  CHECK(group_phrase({"unknown", "", "", 2}, en) == "two unknown objects");
  CHECK(group_phrase({"apple", "red", "big", 3}, nlu().lexicon("zh")) == "三个大红苹果");
}

TEST_CASE("describing the scene") {
  CHECK(describe_scene(paper_scene(), nlu().lexicon("en")) ==
        "Here are three red apples, two green apples, and two baskets to the left and right");
  CHECK(describe_scene(paper_scene(), nlu().lexicon("zh")) ==
        "这里有三个红苹果、两个绿苹果，以及左边和右边的两个篮子");
  SemanticMap one;
  one.objects.push_back(object(1, "fruit", "banana", "yellow"));
  CHECK(describe_scene(one, nlu().lexicon("en")) == "Here is a yellow banana");
  one.objects.push_back(object(2, "container", "box", {}, "back"));
  one.objects.push_back(object(3, "container", "basket", {}, "left"));
  CHECK(describe_scene(one, nlu().lexicon("en")) ==
        "Here are a yellow banana, a box at the back, and a basket to the left");
}

TEST_CASE("every guidance state, in English") {
  const SemanticMap scene = paper_scene();
  const ObjectSpec red{std::string("apple"), std::string("red"), std::nullopt, kQuantityAll};
  CHECK(say(GuidanceState::RulesWanted, "en", scene) ==
        "Here are three red apples, two green apples, and two baskets to the left and right, "
        "please give the rules.");
  CHECK(say(GuidanceState::NotUnderstood, "en", scene)
            .rfind("Sorry, I did not understand that. Here are", 0) == 0);
  CHECK(say(GuidanceState::DestinationMissing, "en", scene, {1, 2, 3}, red) ==
        "Where should the three red apples go? There are two baskets to the left and right.");
  CHECK(say(GuidanceState::DestinationMissing, "en", scene, {1, 2, 3, 4, 5}) ==
        say(GuidanceState::RulesWanted, "en", scene));
  CHECK(say(GuidanceState::ObjectMissing, "en", scene, {}, {},
            {std::string("basket"), std::string("left")}) ==
        "Which objects should go into the left basket? Here are three red apples and two green "
        "apples.");
  CHECK(
      say(GuidanceState::ObjectNotInScene, "en", scene, {}, {std::string("banana"), {}, {}, {}}) ==
      "There are no bananas here. Here are three red apples, two green apples, and two baskets "
      "to the left and right, please give the rules.");
  CHECK(say(GuidanceState::DestinationNotInCell, "en", scene, {}, red,
            {std::string("box"), std::string("back")}) ==
        "There is no box at the back. There are two baskets to the left and right, where should "
        "they go?");
  CHECK(say(GuidanceState::AmbiguousDestination, "en", scene, {}, red,
            {std::string("basket"), std::nullopt}) ==
        "Which basket do you mean: the one to the left or the one to the right?");
  CHECK(say(GuidanceState::Accepted, "en", scene, {1, 2, 3}, red, {}, scene.objects[5]) ==
        "All right, I will put three red apples in the left basket.");
  CHECK(say(GuidanceState::Uncovered, "en", scene, {4, 5}) ==
        "Here are still two green apples, in which basket should they be placed?");
  CHECK(say(GuidanceState::Uncovered, "en", scene, {4}) ==
        "Here is still a green apple, in which basket should it be placed?");
  CHECK(say(GuidanceState::Completed, "en", scene) == "Sorting is completed.");
  CHECK(say(GuidanceState::NothingOnTable, "en", scene) ==
        "There is nothing on the table to sort.");
  CHECK(say(GuidanceState::Stopping, "en", scene) == "Stopping.");
  CHECK(say(GuidanceState::Status, "en", scene) ==
        "Here are three red apples, two green apples, and two baskets to the left and right.");
}

TEST_CASE("every guidance state, in Chinese") {
  const SemanticMap scene = paper_scene();
  const ObjectSpec red{std::string("apple"), std::string("red"), std::nullopt, kQuantityAll};
  CHECK(say(GuidanceState::RulesWanted, "zh", scene) ==
        "这里有三个红苹果、两个绿苹果，以及左边和右边的两个篮子，请给出规则。");
  CHECK(say(GuidanceState::NotUnderstood, "zh", scene).rfind("抱歉，我没有听懂。", 0) == 0);
  CHECK(say(GuidanceState::DestinationMissing, "zh", scene, {1, 2, 3}, red) ==
        "三个红苹果应该放到哪里？这里有左边和右边的两个篮子。");
  CHECK(say(GuidanceState::ObjectMissing, "zh", scene, {}, {},
            {std::string("basket"), std::string("left")}) ==
        "哪些东西应该放到左边的篮子里？这里有三个红苹果和两个绿苹果。");
  CHECK(
      say(GuidanceState::ObjectNotInScene, "zh", scene, {}, {std::string("banana"), {}, {}, {}}) ==
      "这里没有香蕉。这里有三个红苹果、两个绿苹果，以及左边和右边的两个篮子，请给出规则。");
  CHECK(say(GuidanceState::DestinationNotInCell, "zh", scene, {}, red,
            {std::string("box"), std::string("back")}) ==
        "后面没有盒子。这里有左边和右边的两个篮子，应该放到哪里？");
  CHECK(say(GuidanceState::AmbiguousDestination, "zh", scene, {}, red,
            {std::string("basket"), std::nullopt}) == "您指的是哪个篮子：左边的还是右边的？");
  CHECK(say(GuidanceState::Accepted, "zh", scene, {1, 2, 3}, red, {}, scene.objects[5]) ==
        "好的，我会把三个红苹果放到左边的篮子里。");
  CHECK(say(GuidanceState::Uncovered, "zh", scene, {4, 5}) ==
        "这里还有两个绿苹果，应该放到哪个篮子里？");
  CHECK(say(GuidanceState::Completed, "zh", scene) == "分拣完成。");
  CHECK(say(GuidanceState::NothingOnTable, "zh", scene) == "桌上没有需要分拣的东西。");
  CHECK(say(GuidanceState::Stopping, "zh", scene) == "好的，停止。");
  CHECK(say(GuidanceState::Status, "zh", scene) ==
        "这里有三个红苹果、两个绿苹果，以及左边和右边的两个篮子。");
}

TEST_CASE("guidance speaks from the operator's side when asked") {
  const SemanticMap scene = paper_scene();
  CHECK(say(GuidanceState::Accepted, "en", scene, {1, 2, 3}, {}, {}, scene.objects[5],
            Viewpoint::Operator) == "All right, I will put three red apples in the right basket.");
  SemanticMap one_side = scene;
  one_side.objects.pop_back();  // only the robot's left basket
  CHECK(describe_scene(one_side, nlu().lexicon("en"), Viewpoint::Operator) ==
        "Here are three red apples, two green apples, and a basket to the right");
}
