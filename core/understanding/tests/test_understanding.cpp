// Syntax pre-processing, the syntax tree and semantic analysis, English and Chinese.
#include <nlohmann/json.hpp>

#include "helpers.hpp"

using namespace sortcell;
using namespace sortcell::understanding;
using sortcell::understanding::test::nlu;

namespace {

Command parse(const std::string& text, const std::string& lang = "auto") {
  return nlu().understand(text, lang);
}

nlohmann::json parse_json(const std::string& text) {
  return nlohmann::json::parse(command_to_json(parse(text)));
}

}  // namespace

TEST_CASE("the paper's commands in English") {
  auto c = parse("Sort fruit.");
  CHECK(c.intent == Intent::Sort);
  CHECK(c.object.name == std::string("fruit"));
  CHECK_FALSE(c.object.quantity.has_value());
  CHECK_FALSE(c.destination.location.has_value());
  CHECK_FALSE(c.complete);
  c = parse("Place all red apples in the left basket.");
  CHECK(c.intent == Intent::Sort);
  CHECK(c.object.name == std::string("apple"));
  CHECK(c.object.colour == std::string("red"));
  CHECK(c.object.quantity == kQuantityAll);
  CHECK(c.destination.name == std::string("basket"));
  CHECK(c.destination.location == std::string("left"));
  CHECK(c.complete);
  CHECK(c.language == "en");
}

TEST_CASE("the paper's commands in Chinese") {
  auto c = parse("分拣水果。");
  CHECK(c.intent == Intent::Sort);
  CHECK(c.object.name == std::string("fruit"));
  CHECK_FALSE(c.complete);
  CHECK(c.language == "zh");
  c = parse("把所有红苹果放到左边的篮子里。");
  CHECK(c.object.name == std::string("apple"));
  CHECK(c.object.colour == std::string("red"));
  CHECK(c.object.quantity == kQuantityAll);
  CHECK(c.destination.name == std::string("basket"));
  CHECK(c.destination.location == std::string("left"));
  CHECK(c.complete);
}

TEST_CASE("both word orders, in both languages") {
  for (const char* text :
       {"in the left basket put the red apples", "the red apples go in the left basket",
        "red apples into the basket on the left", "左边的篮子里放红苹果", "将红苹果放进左边的筐里",
        "红苹果都放到左边的篮子里"}) {
    INFO(text);
    const auto c = parse(text);
    CHECK(c.intent == Intent::Sort);
    CHECK(c.object.name == std::string("apple"));
    CHECK(c.object.colour == std::string("red"));
    CHECK(c.destination.location == std::string("left"));
    CHECK(c.complete);
  }
}

TEST_CASE("syntax pre-processing drops irrelevant modifiers") {
  auto a = nlu().analyse("Could you please carefully put the apple in the box now");
  CHECK(a.dropped == std::vector<std::string>{"could you please", "carefully", "now"});
  CHECK(a.command.object.name == std::string("apple"));
  a = nlu().analyse("请帮我小心地把苹果放到盒子里");
  CHECK(a.dropped == std::vector<std::string>{"请", "帮我", "小心地"});
  CHECK(a.command.destination.name == std::string("box"));
}

TEST_CASE("the syntax tree: verb root, noun phrases below, adjectives and localities under them") {
  const SyntaxTree tree = nlu().tree("Place all red apples in the left basket.");
  CHECK(tree.kind == "command");
  CHECK(tree.word == "place");
  REQUIRE(tree.children.size() == 2);
  const auto& object = tree.children[0];
  CHECK(object.kind == "np");
  CHECK(object.role == "object");
  CHECK(object.value == "apple");
  REQUIRE(object.children.size() == 2);
  CHECK(object.children[0].kind == "quantity");
  CHECK(object.children[1].kind == "colour");
  const auto& destination = tree.children[1];
  CHECK(destination.role == "destination");
  CHECK(destination.value == "basket");
  bool locality = false;
  for (const auto& c : destination.children) locality |= c.kind == "locality" && c.value == "left";
  CHECK(locality);
  const SyntaxTree zh = nlu().tree("把红苹果放到左边的篮子里");
  CHECK(zh.word == "放");
  REQUIRE(zh.children.size() == 2);
  CHECK(zh.children[0].role == "object");
  CHECK(zh.children[1].role == "destination");
}

TEST_CASE("quantities") {
  CHECK(parse("put all apples left").object.quantity == kQuantityAll);
  CHECK(parse("put every apple left").object.quantity == kQuantityAll);
  CHECK(parse("put each pear left").object.quantity == kQuantityAll);
  CHECK(parse("put the apples left").object.quantity == kQuantityAll);
  CHECK(parse("put apples left").object.quantity == kQuantityAll);
  CHECK(parse("put an apple left").object.quantity == 1);
  CHECK(parse("put the apple left").object.quantity == 1);
  CHECK(parse("put one apple left").object.quantity == 1);
  CHECK(parse("put 1 apple left").object.quantity == 1);
  CHECK(parse("put three apples left").object.quantity == 3);
  CHECK(parse("put 12 apples left").object.quantity == 12);
  CHECK_FALSE(parse("put apple left").object.quantity.has_value());
  CHECK(parse("把三个苹果放到左边").object.quantity == 3);
  CHECK(parse("把两个苹果放到左边").object.quantity == 2);
  CHECK(parse("把十二个苹果放到左边").object.quantity == 12);
  CHECK(parse("把所有苹果放到左边").object.quantity == kQuantityAll);
  CHECK(parse("把一个苹果放到左边").object.quantity == 1);
  CHECK_FALSE(parse("把苹果放到左边").object.quantity.has_value());
  auto j = parse_json("put three apples left");
  CHECK(j["object"]["quantity"] == 3);
  CHECK(parse_json("put the apple left")["object"]["quantity"] == "one");
  CHECK(parse_json("put all apples left")["object"]["quantity"] == "all");
  CHECK(parse_json("sort fruit")["object"]["quantity"].is_null());
  // A count before "of" counts the phrase after it.
  auto c = parse("put two of the apples on the right");
  CHECK(c.object.name == std::string("apple"));
  CHECK(c.object.quantity == 2);
  CHECK(c.complete);
  CHECK(parse("put one of the red apples left").object.colour == std::string("red"));
  CHECK(parse("put the rest of the apples left").object.quantity == kQuantityAll);
  CHECK(parse("put those apples left").object.quantity == kQuantityAll);
  CHECK(parse("put those that are red left").object.quantity == kQuantityAll);
  CHECK(parse("put those plum left").object.quantity == 1);  // a slip: one plum
}

TEST_CASE("orange is a colour before a noun, else the fruit") {
  auto c = parse("put the orange apples in the orange basket on the right");
  CHECK(c.object.name == std::string("apple"));
  CHECK(c.object.colour == std::string("orange"));
  CHECK(c.destination.name == std::string("basket"));
  c = parse("put the oranges to the right");
  CHECK(c.object.name == std::string("orange"));
  CHECK_FALSE(c.object.colour.has_value());
  CHECK(parse("把橙子放到右边").object.name == std::string("orange"));
}

TEST_CASE("destinations: by location only, by container, sizes") {
  auto c = parse("put the big red apples on the left");
  CHECK(c.object.size == std::string("big"));
  CHECK_FALSE(c.destination.name.has_value());
  CHECK(c.destination.location == std::string("left"));
  CHECK(c.complete);
  c = parse("put the apples in the basket");
  CHECK(c.destination.name == std::string("basket"));
  CHECK_FALSE(c.complete);  // a container without a usable location
  c = parse("put the box in the basket at the back");
  CHECK(c.object.name == std::string("box"));
  CHECK(c.destination.name == std::string("basket"));
  CHECK(c.destination.location == std::string("back"));
  c = parse("move the small bananas from the table to the front");
  CHECK(c.object.size == std::string("small"));
  CHECK(c.destination.location == std::string("front"));
  c = parse("move red apples leftwards");
  CHECK(c.destination.location == std::string("left"));
  // A place is complete before the next noun: the pears are a second object, not a
  // destination named "pear".
  const auto a = nlu().analyse("put apples on the left and pears on the right");
  CHECK(a.command.object.name == std::string("apple"));
  CHECK(a.command.destination.location == std::string("left"));
  CHECK_FALSE(a.command.destination.name.has_value());
  c = parse("put the apples in the left and right baskets");
  CHECK(c.destination.name == std::string("basket"));
  CHECK(c.destination.location == std::string("left"));
  c = parse("把小香蕉放到前面");
  CHECK(c.object.size == std::string("small"));
  CHECK(c.destination.location == std::string("front"));
}

TEST_CASE("a pronoun after the verb refers to the object picked before it") {
  for (const char* text :
       {"pick up the pear, then place it in the right basket",
        "take the lemons and put them in the back", "get rid of the lemons, put them in the back",
        "grab the lemons. put them in the back"}) {
    CAPTURE(text);
    const auto c = parse(text);
    CHECK(c.object.name.has_value());
    CHECK(c.destination.location.has_value());
    CHECK(c.complete);
  }
  // "get rid of" is a verb: the lemons are the object, not a source ("out of the box").
  const auto c = parse("get rid of the lemons");
  CHECK(c.object.name == std::string("lemon"));
  CHECK_FALSE(c.complete);
}

TEST_CASE("a relative clause describes the phrase before it") {
  for (const char* text : {"put the apples that are red in the left basket",
                           "apples which are red go to the basket on the left"}) {
    INFO(text);
    const auto c = parse(text);
    CHECK(c.object.name == std::string("apple"));
    CHECK(c.object.colour == std::string("red"));
    CHECK(c.object.quantity == kQuantityAll);
    CHECK(c.destination.location == std::string("left"));
    CHECK(c.complete);
  }
  auto c = parse("move the apples which are small and green to the back");
  CHECK(c.object.size == std::string("small"));
  CHECK(c.object.colour == std::string("green"));
  // Where the object lies is not where it goes.
  for (const char* text : {"put the apple that is on the left into the right basket",
                           "put the apple that is on the left to the right"}) {
    INFO(text);
    const auto a = nlu().analyse(text);
    CHECK(a.command.destination.location == std::string("right"));
    CHECK(a.command.complete);
    CHECK(std::find(a.notes.begin(), a.notes.end(),
                    "the location of the object to sort is not used") != a.notes.end());
  }
  // A clause about the destination, or the only place named, is the destination.
  for (const char* text : {"put the apples in the basket that is on the left",
                           "put the apples that are there in the basket on the left"}) {
    INFO(text);
    c = parse(text);
    CHECK(c.destination.name == std::string("basket"));
    CHECK(c.destination.location == std::string("left"));
  }
}

TEST_CASE("several commands in one text") {
  auto all = nlu().understand_all("put the apples on the left and the pears on the right");
  REQUIRE(all.size() == 2);
  CHECK(all[0].object.name == std::string("apple"));
  CHECK(all[0].destination.location == std::string("left"));
  CHECK(all[0].text == "put the apples on the left");
  CHECK(all[1].object.name == std::string("pear"));
  CHECK(all[1].destination.location == std::string("right"));
  CHECK(all[1].complete);
  // An object without a name is the one named before; a plural pronoun counts all.
  all = nlu().understand_all(
      "put the red apples in the left basket and the green ones in the right basket");
  REQUIRE(all.size() == 2);
  CHECK(all[1].object.name == std::string("apple"));
  CHECK(all[1].object.colour == std::string("green"));
  CHECK(all[1].object.quantity == kQuantityAll);
  CHECK(all[1].destination.name == std::string("basket"));
  CHECK(nlu().understand_all("red apples left, green apples right, lemons to the back").size() ==
        3);
  all = nlu().understand_all("把红苹果放到左边，把绿苹果放到右边");
  REQUIRE(all.size() == 2);
  CHECK(all[1].object.colour == std::string("green"));
  CHECK(all[1].destination.location == std::string("right"));
  // Several objects for one place: one command each.
  all = nlu().understand_all("put the apples and the pears on the left");
  REQUIRE(all.size() == 2);
  CHECK(all[1].object.name == std::string("pear"));
  CHECK(all[1].destination.location == std::string("left"));
  // Several colours (or sizes) of one object: one command each.
  all = nlu().understand_all("put the red and the green apples in the left basket");
  REQUIRE(all.size() == 2);
  CHECK(all[0].object.colour == std::string("red"));
  CHECK(all[1].object.colour == std::string("green"));
  CHECK(all[1].object.name == std::string("apple"));
  CHECK(all[1].destination.location == std::string("left"));
  CHECK(nlu().understand_all("put the big red apples on the left").size() == 1);
  all = nlu().understand_all("把香蕉和梨都放到右边");  // 都 counts for both
  REQUIRE(all.size() == 2);
  CHECK(all[0].object.quantity == kQuantityAll);
  CHECK(all[1].object.quantity == kQuantityAll);
  // One command: modifiers joined by "and", a stop, a relative clause's place.
  for (const char* text :
       {"put the apples in the left and right baskets", "put the apples on the left and then stop",
        "Place all red apples in the left basket."})
    CHECK(nlu().understand_all(text).size() == 1);
  CHECK(nlu()
            .understand_all("put the apple that is on the left and the pear in the right basket")
            .back()
            .destination.location == std::string("right"));
  const auto j =
      nlohmann::json::parse(analysis_to_json(nlu().analyse("apples left and pears right"), false));
  REQUIRE(j["then"].size() == 1);
  CHECK(j["then"][0]["object"]["name"] == "pear");
}

TEST_CASE("a self-correction replaces what it corrects") {
  for (const char* text :
       {"put the apples on the left, sorry, on the right",
        "put the apples on the left. I mean on the right", "把苹果放到左边，不对，放到右边"}) {
    INFO(text);
    const auto all = nlu().understand_all(text);
    REQUIRE(all.size() == 1);
    CHECK(all[0].object.name == std::string("apple"));
    CHECK(all[0].destination.location == std::string("right"));
  }
  auto all =
      nlu().understand_all("put the red apples, I mean the green apples, in the left basket");
  REQUIRE(all.size() == 1);
  CHECK(all[0].object.colour == std::string("green"));
  all = nlu().understand_all("put the apples on the left, sorry, the pears on the left");
  REQUIRE(all.size() == 1);
  CHECK(all[0].object.name == std::string("pear"));
  // The correction stays in its clause.
  all =
      nlu().understand_all("put the apples left and the pears right, sorry, the pears in the back");
  REQUIRE(all.size() == 2);
  CHECK(all[0].destination.location == std::string("left"));
  CHECK(all[1].destination.location == std::string("back"));
  // Nothing before it: nothing corrected. "wait" still stops.
  CHECK(parse("sorry, put the apples on the left").destination.location == std::string("left"));
  CHECK(parse("put the apples left, no wait, right").intent == Intent::Stop);
}

TEST_CASE("a command that excludes objects is not a rule") {
  for (const char* text : {"put the apples that are not red in the left basket",
                           "don't put the bananas in the left basket",
                           "put all apples except the red ones on the left",
                           "不要把红苹果放到左边的篮子里", "除了红苹果以外，把苹果放到左边"}) {
    INFO(text);
    const auto a = nlu().analyse(text);
    CHECK(a.command.intent == Intent::Unknown);
    CHECK_FALSE(a.command.object.name.has_value());
    CHECK_FALSE(a.command.complete);
    CHECK_FALSE(a.notes.empty());
  }
  CHECK(parse("stop, don't move").intent == Intent::Stop);
}

TEST_CASE("intents besides sorting") {
  CHECK(parse("stop").intent == Intent::Stop);
  CHECK(parse("Stop now, please!").intent == Intent::Stop);
  CHECK(parse("停下来").intent == Intent::Stop);
  CHECK(parse("what do you see?").intent == Intent::Status);
  CHECK(parse("What's on the table").intent == Intent::Status);
  CHECK(parse("你看到了什么").intent == Intent::Status);
  CHECK(parse("list the rules").intent == Intent::ListRules);
  CHECK(parse("what are the rules").intent == Intent::ListRules);
  CHECK(parse("有哪些规则").intent == Intent::ListRules);
  auto f = parse("forget all rules");
  CHECK(f.intent == Intent::ForgetRules);
  CHECK_FALSE(f.rule_index.has_value());
  CHECK(parse("forget rule 2").rule_index == 2);
  CHECK(parse("delete the second rule").rule_index == 2);
  CHECK(parse("forget rule number three").rule_index == 3);
  CHECK(parse("忘记第二条规则").rule_index == 2);
  CHECK(parse("删除所有规则").intent == Intent::ForgetRules);
  CHECK_FALSE(parse("删除所有规则").rule_index.has_value());
  auto j = parse_json("forget rule 2");
  CHECK(j["intent"] == "forget_rules");
  CHECK(j["rule_index"] == 2);
  CHECK(parse("rotate the red block to the right").intent == Intent::Unknown);
  CHECK(parse("open the drawer").intent == Intent::Unknown);
  CHECK(parse("what is the weather like").intent == Intent::Unknown);
}

TEST_CASE("the operator's viewpoint swaps left and right") {
  auto c = nlu().understand("put the apples on the left", "en", Viewpoint::Operator);
  CHECK(c.destination.location == std::string("right"));
  c = nlu().understand("把苹果放到右边", "zh", Viewpoint::Operator);
  CHECK(c.destination.location == std::string("left"));
  c = nlu().understand("put the apples at the back", "en", Viewpoint::Operator);
  CHECK(c.destination.location == std::string("back"));
}

TEST_CASE("the parse JSON follows DESIGN.md exactly") {
  const auto j = parse_json("Place all red apples in the left basket.");
  CHECK(j["intent"] == "sort");
  CHECK(j["object"] ==
        nlohmann::json(
            {{"name", "apple"}, {"colour", "red"}, {"size", nullptr}, {"quantity", "all"}}));
  CHECK(j["destination"] == nlohmann::json({{"name", "basket"}, {"location", "left"}}));
  CHECK(j["complete"] == true);
  const auto zh = parse_json("把苹果放进筐里");
  CHECK(zh["object"]["name"] == "apple");
  CHECK(zh["destination"]["name"] == "basket");
  CHECK(zh["complete"] == false);
  const auto with_tree =
      nlohmann::json::parse(analysis_to_json(nlu().analyse("put the apple left"), true));
  CHECK(with_tree["tree"]["kind"] == "command");
  CHECK(with_tree.contains("dropped"));
}

TEST_CASE("bad input never crashes: empty, very long, binary, mixed, unknown") {
  CHECK(parse("").intent == Intent::Unknown);
  CHECK(parse("   \n\t ").intent == Intent::Unknown);
  std::string long_text;
  while (long_text.size() < 10000) long_text += "put the red apples in the left basket and ";
  long_text.resize(10000);
  CHECK(parse(long_text).intent == Intent::Sort);
  CHECK(parse(std::string(10000, 'a')).intent == Intent::Unknown);
  std::string binary;
  for (int i = 0; i < 4096; ++i) binary += static_cast<char>((i * 131 + 7) % 256);
  const auto b = parse(binary);
  CHECK_NOTHROW(command_to_json(b));
  CHECK_NOTHROW(analysis_to_json(nlu().analyse(binary), true));
  auto mixed = parse("把 red apples 放到 left 的篮子里");
  CHECK(mixed.language == "zh");
  CHECK(mixed.object.name == std::string("apple"));
  CHECK(mixed.object.colour == std::string("red"));
  CHECK(mixed.destination.location == std::string("left"));
  CHECK(parse("blorp zibble quux").intent == Intent::Unknown);
  const auto unknown_noun = nlu().analyse("put the kiwano in the left basket");
  CHECK(unknown_noun.command.object.name == std::string("kiwano"));
  CHECK(unknown_noun.unknown == std::vector<std::string>{"kiwano"});
  CHECK(parse("放放放放放放的的的里里里").intent == Intent::Sort);  // incomplete, harmless
  CHECK_FALSE(parse("放放放放放放的的的里里里").complete);
  CHECK(parse("Put the apples", "zh").intent == Intent::Sort);  // latin words read with en
}
