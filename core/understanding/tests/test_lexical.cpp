// Lexical analysis: lexicon files, English tokenising and normalisation,
// Chinese segmentation, numerals, part-of-speech tags.
#include <filesystem>
#include <fstream>

#include "helpers.hpp"
#include "sortcell/understanding/lexicon.hpp"

using namespace sortcell::understanding;
using sortcell::understanding::test::nlu;

namespace {

std::vector<std::string> surfaces(const std::vector<Token>& tokens) {
  std::vector<std::string> out;
  for (const auto& t : tokens) out.push_back(t.boundary ? "." : t.normalised);
  return out;
}

struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& text) {
    path = std::filesystem::temp_directory_path() /
           ("sortcell-lexicon-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".yaml");
    std::ofstream(path) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
};

}  // namespace

TEST_CASE("the lexicons load and list every word by class with canonical values") {
  const Lexicon& en = nlu().lexicon("en");
  const Lexicon& zh = nlu().lexicon("zh");
  CHECK(en.language() == "en");
  CHECK(zh.language() == "zh");
  bool apple = false;
  for (const auto& e : en.entries(WordClass::Object))
    apple |= e.surface == "apple" && e.value == "apple" && e.category == "fruit";
  CHECK(apple);
  bool basket = false;
  for (const auto& e : zh.entries(WordClass::Container))
    basket |= e.surface == "筐" && e.value == "basket";
  CHECK(basket);
  CHECK(en.word_for(WordClass::Location, "left") == "left");
  CHECK(zh.word_for(WordClass::Location, "left") == "左边");
  CHECK(en.plural("strawberry") == "strawberries");
  CHECK(en.plural("peach") == "peaches");
  CHECK(en.plural("box") == "boxes");
  CHECK(en.plural("tomato") == "tomatoes");
  CHECK(en.plural("fruit") == "fruits");
}

TEST_CASE("bad lexicon files are reported with file, line and column") {
  TempFile unknown("language: en\nversion: 1\ncolours:\n  red: [red]\nflavours: [sweet]\n");
  auto r = load_lexicon(unknown.path);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message() == unknown.path.string() + ":5:1: error: unknown section 'flavours'");
  TempFile wrong("language: en\ncolours:\n  red: red\n");
  r = load_lexicon(wrong.path);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find(":3:8: error: expected a list of words") != std::string::npos);
  TempFile broken("language: en\ncolours: [\n");
  CHECK_FALSE(load_lexicon(broken.path).ok());
  CHECK_FALSE(load_lexicon("/no/such/lexicon.yaml").ok());
  TempFile pronouns("language: en\npronouns:\n  singular: [it]\n  dual: [both of them]\n");
  r = load_lexicon(pronouns.path);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message() ==
        pronouns.path.string() + ":4:3: error: unknown key 'dual', expected singular or plural");
}

TEST_CASE("pronouns: a list is singular, a map says which are plural") {
  TempFile list("language: en\npronouns: [it, them]\n");
  auto r = load_lexicon(list.path);
  REQUIRE(r.ok());
  for (const auto& e : r->entries(WordClass::Pronoun)) CHECK(e.value == "singular");
  bool ones = false;
  for (const auto& e : nlu().lexicon("en").entries(WordClass::Pronoun))
    ones |= e.surface == "ones" && e.value == "plural";
  CHECK(ones);
}

TEST_CASE("English tokens: case, punctuation, contractions, phrases and plurals") {
  auto tokens = nlu().tokenise("Please PUT the Strawberries, into the left-hand BOX!", "en");
  CHECK(surfaces(tokens) == std::vector<std::string>{"please", "put", "the", "strawberry", ".",
                                                     "into", "the", "left hand", "box", "."});
  CHECK(tokens[3].plural);
  CHECK(tokens[3].word_class == WordClass::Object);
  CHECK(tokens[7].word_class == WordClass::Location);
  CHECK(tokens[7].value == "left");
  tokens = nlu().tokenise("what's on the table", "en");
  REQUIRE(tokens.size() == 1);
  CHECK(tokens[0].word_class == WordClass::Status);
  tokens = nlu().tokenise("pick up two star fruits", "en");
  CHECK(surfaces(tokens) == std::vector<std::string>{"pick up", "two", "star fruit"});
  CHECK(tokens[2].value == "carambola");
  tokens = nlu().tokenise("twenty one apples and 3 pears", "en");
  REQUIRE(tokens.size() == 5);
  CHECK(tokens[0].value == "21");
  CHECK(tokens[3].value == "3");
}

TEST_CASE("English misspellings are corrected by edit distance, short words are not") {
  auto a = nlu().analyse("put the aples in the rigth bascket");
  CHECK(a.command.object.name == std::string("apple"));
  CHECK(a.command.destination.location == std::string("right"));
  CHECK(a.command.destination.name == std::string("basket"));
  CHECK(a.corrected.at("aples") == "apples");
  CHECK(a.corrected.at("bascket") == "basket");
  CHECK(edit_distance("rigth", "right") == 1);  // a swap is one edit
  CHECK(edit_distance("kitten", "sitting") == 3);
  // "lift" is one letter from "left" but too short to correct: it stays a verb of its own.
  auto lift = nlu().analyse("lift the apple");
  CHECK(lift.corrected.empty());
  CHECK(lift.command.intent == sortcell::Intent::Unknown);
}

TEST_CASE("Chinese segmentation: forward and backward maximum matching") {
  const Lexicon& zh = nlu().lexicon("zh");
  const std::u32string text = decode_utf8("把所有红苹果放到左边的篮子里");
  const std::vector<std::string> expected{"把", "所有", "红", "苹果", "放",
                                          "到", "左边", "的", "篮子", "里"};
  CHECK(segment_forward(text, zh) == expected);
  CHECK(segment_backward(text, zh) == expected);
  CHECK(segment(text, zh) == expected);
  // Where the two differ, the bidirectional rule picks the one with fewer words.
  const std::u32string status = decode_utf8("桌子上有什么");
  CHECK(segment(status, zh).size() <= segment_forward(status, zh).size());
  auto tokens = nlu().tokenise("请把三个大红苹果放进后面的筐里", "zh");
  CHECK(surfaces(tokens) == std::vector<std::string>{"请", "把", "三", "个", "大", "红", "苹果",
                                                     "放", "进", "后面", "的", "筐", "里"});
  CHECK(tokens[2].word_class == WordClass::Number);
  CHECK(tokens[2].value == "3");
  CHECK(tokens[5].word_class == WordClass::Colour);
  CHECK(tokens[11].value == "basket");
}

TEST_CASE("Chinese numerals") {
  CHECK(parse_number_zh(U"一") == 1);
  CHECK(parse_number_zh(U"两") == 2);
  CHECK(parse_number_zh(U"十") == 10);
  CHECK(parse_number_zh(U"十二") == 12);
  CHECK(parse_number_zh(U"二十三") == 23);
  CHECK(parse_number_zh(U"一百零五") == 105);
  CHECK(parse_number_zh(U"苹果") == -1);
  CHECK(parse_number_zh(U"") == -1);
}

TEST_CASE("UTF-8 decoding skips invalid bytes") {
  CHECK(decode_utf8("a\xff\xfe"
                    "b") == U"ab");
  CHECK(decode_utf8("\xe8\x8b\xb9\xe6\x9e\x9c") == U"苹果");
  CHECK(decode_utf8("\xe8\x8b") == U"");  // cut short
  CHECK(encode_utf8(U"左边") == "左边");
}
