// Lexical analysis, private to the understanding library.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "sortcell/understanding/understanding.hpp"

namespace sortcell::understanding {

// The single content words of a lexicon (and their plurals), for misspellings.
struct SpellIndex {
  SpellIndex() = default;
  explicit SpellIndex(const Lexicon& lexicon);
  // The one key within edit distance 1 (5-7 letters) or 2 (8 or more); "" if none or a tie.
  std::string correct(const std::string& word) const;
  std::vector<std::string> keys;
};

std::vector<Token> lex_english(std::string_view text, const Lexicon& lexicon,
                               const SpellIndex& spelling,
                               std::map<std::string, std::string>* corrected);
std::vector<Token> lex_chinese(std::string_view text, const Lexicon& zh, const Lexicon& en,
                               const SpellIndex& en_spelling,
                               std::map<std::string, std::string>* corrected);

}  // namespace sortcell::understanding
