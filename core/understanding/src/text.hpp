// Text helpers private to the understanding library.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sortcell::understanding {

std::string lower_ascii(std::string_view text);
// English word tokenising: lower case, hyphens split, contractions expanded
// ("what's" -> "what is", "don't" -> "do not"), punctuation removed.
// With keep_boundaries, clause punctuation becomes a "." word.
std::vector<std::string> split_words(std::string_view text, bool keep_boundaries = false);
std::string join_words(const std::vector<std::string>& words, std::size_t begin = 0,
                       std::size_t end = std::string::npos);
// Punctuation that ends a clause: . , ; : ! ? and their CJK forms.
bool is_clause_punct(char32_t c);
bool is_word_char(char32_t c);  // letters (any script but CJK), digits, apostrophes

}  // namespace sortcell::understanding
