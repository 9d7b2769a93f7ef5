// A lexicon: every word (or fixed phrase) the understanding knows in one
// language, with its word class and its canonical English value. Lexicons are
// data files (configs/lexicon/<lang>.yaml); see docs/understanding.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "sortcell/result.hpp"

namespace sortcell::understanding {

// Word classes double as the part-of-speech tags of the lexical analysis.
enum class WordClass {
  Object,        // a thing to sort: apple (value "apple", category "fruit")
  Category,      // a whole category or any object: fruit, object, thing
  Container,     // a destination: basket, box, bin
  Colour,        // red, green
  Size,          // big, small
  Location,      // left, right, back, front
  LocalityNoun,  // side, corner: nouns that only carry a location
  Surface,       // table, board: where objects lie (never a destination)
  Quantity,      // all, every, a, the, 所有 (value: all | one | definite)
  Number,        // two, 3, 三 (value: the integer)
  Ordinal,       // second, 第 (value: the integer, or "" for a marker like 第)
  Classifier,    // 个, 只: counted-noun measure words
  PlaceVerb,     // put, place, sort, 放
  OtherVerb,     // open, rotate, lift: actions the cell does not do
  ForgetVerb,    // forget, delete, 忘记
  ListVerb,      // list, show, 列出
  RuleNoun,      // rule, 规则
  Stop,          // stop, halt, 停
  Status,        // what do you see, 你看到了什么
  DestMarker,    // in, into, to, 到, 进
  SourceMarker,  // from, off
  ObjectMarker,  // 把, 将 (the object comes next)
  Postposition,  // 里, 上: closes a destination phrase in Chinese
  Conjunction,   // and, then
  Pronoun,       // it, them
  Relative,      // that are, which is: what follows describes the phrase before
  Negation,      // not, except, 不要: a rule cannot exclude objects
  Correction,    // i mean, sorry, 不对: what follows replaces what came before
  Drop,          // please, carefully, 请, 帮我: removed before the syntax analysis
};
const char* to_string(WordClass word_class);

struct LexEntry {
  std::string surface;  // as written in the lexicon, lower case ("star fruit", "苹果")
  WordClass word_class = WordClass::Drop;
  std::string value;     // canonical English lemma or value ("apple", "left", "all", "3")
  std::string category;  // Object only: its category ("fruit")
};

class Lexicon {
 public:
  const std::string& language() const { return language_; }
  const std::vector<LexEntry>& entries() const { return entries_; }
  // The entries of one class, in file order (surface words with their values).
  std::vector<LexEntry> entries(WordClass word_class) const;
  // Every entry whose surface is exactly `surface` (a word may be in two classes: orange).
  std::vector<const LexEntry*> find(std::string_view surface) const;
  // English plural of a lemma: irregular forms from the file, else the spelling rules.
  std::string plural(std::string_view lemma) const;
  // Possible singulars of an English word ("boxes" -> "boxe", "box"), irregular ones first.
  std::vector<std::string> singular_candidates(std::string_view word) const;
  // The word to say for a value of a class: its first surface in the file
  // ("red" -> "红", "left" -> "左边"); the value itself when none is listed.
  std::string word_for(WordClass word_class, std::string_view value) const;
  // Longest surface, in words (English) or characters (Chinese, code points).
  std::size_t max_phrase_length() const { return max_phrase_length_; }

  // Builds from entries (load_lexicon does this after reading the file).
  Lexicon(std::string language, std::vector<LexEntry> entries,
          std::unordered_map<std::string, std::string> irregular_plurals = {});
  Lexicon() = default;

 private:
  std::string language_;
  std::vector<LexEntry> entries_;
  std::unordered_multimap<std::string, std::size_t> index_;
  std::unordered_map<std::string, std::string> plurals_;
  std::unordered_map<std::string, std::string> singulars_;  // irregular plural -> singular
  std::size_t max_phrase_length_ = 1;
};

// Reads configs/lexicon/<lang>.yaml. Errors are `FILE:LINE:COL: error: message`.
Result<Lexicon> load_lexicon(const std::filesystem::path& path);

// Where the lexicon files are: $SORTCELL_LEXICON_DIR, else the source tree's
// configs/lexicon, else the install's share/sortcell/configs/lexicon.
std::filesystem::path default_lexicon_dir();

// UTF-8 helpers shared by the analysis steps.
std::u32string decode_utf8(std::string_view text);  // invalid bytes are skipped
std::string encode_utf8(std::u32string_view text);
bool is_cjk(char32_t c);
std::size_t utf8_length(std::string_view text);  // code points

}  // namespace sortcell::understanding
