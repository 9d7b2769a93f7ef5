// Lexical analysis: English tokenising with normalisation (case, punctuation,
// plurals, misspellings), Chinese segmentation by maximum matching, and
// part-of-speech tags from the lexicon.
#include "lexical.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "text.hpp"

namespace sortcell::understanding {

namespace {

constexpr std::size_t kMaxWords = 400;  // longer texts are cut: commands are short

bool pluralisable(WordClass c) {
  return c == WordClass::Object || c == WordClass::Category || c == WordClass::Container ||
         c == WordClass::LocalityNoun || c == WordClass::Surface || c == WordClass::RuleNoun;
}

// Words worth correcting: nouns and adjectives, not function words ("a" is one edit
// from "an") nor verbs (an unknown noun such as "slider" must not become "slide").
bool correctable(WordClass c) {
  switch (c) {
    case WordClass::Object:
    case WordClass::Category:
    case WordClass::Container:
    case WordClass::Colour:
    case WordClass::Size:
    case WordClass::Location:
    case WordClass::RuleNoun:
    case WordClass::Number:
    case WordClass::Ordinal:
    case WordClass::LocalityNoun:
    case WordClass::Surface:
      return true;
    default:
      return false;
  }
}

Token make_token(const std::string& surface, const std::string& normalised,
                 std::vector<const LexEntry*> entries, bool plural) {
  Token t;
  t.surface = surface;
  t.normalised = normalised;
  t.plural = plural;
  for (const auto* e : entries) t.readings.push_back(*e);
  const LexEntry& first = t.readings.front();
  t.word_class = first.word_class;
  t.value = first.value;
  t.category = first.category;
  return t;
}

Token unknown_token(const std::string& surface) {
  Token t;
  t.surface = t.normalised = surface;
  t.known = false;
  return t;
}

bool all_digits(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_zh_numeral(char32_t c) {
  return std::u32string_view(U"零〇一二两三四五六七八九十百千万").find(c) !=
         std::u32string_view::npos;
}

std::size_t numeral_run(std::u32string_view text, std::size_t begin) {
  std::size_t n = 0;
  while (begin + n < text.size() && is_zh_numeral(text[begin + n])) ++n;
  return n;
}

std::size_t numeral_run_back(std::u32string_view text, std::size_t end) {
  std::size_t n = 0;
  while (n < end && is_zh_numeral(text[end - 1 - n])) ++n;
  return n;
}

bool in_lexicon(const Lexicon& lexicon, std::u32string_view word) {
  return !lexicon.find(encode_utf8(word)).empty();
}

}  // namespace

SpellIndex::SpellIndex(const Lexicon& lexicon) {
  for (const auto& e : lexicon.entries()) {
    if (!correctable(e.word_class) || e.surface.find(' ') != std::string::npos) continue;
    keys.push_back(e.surface);
    if (pluralisable(e.word_class)) keys.push_back(lexicon.plural(e.surface));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

std::string SpellIndex::correct(const std::string& word) const {
  const std::size_t length = utf8_length(word);
  if (length < 5) return {};  // short words are too close to each other ("lift", "left")
  const int allowed = length >= 8 ? 2 : 1;
  int best = allowed + 1;
  std::string choice;
  bool tie = false;
  for (const auto& key : keys) {
    const auto diff = static_cast<long>(key.size()) - static_cast<long>(word.size());
    if (diff > allowed || -diff > allowed) continue;
    const int d = edit_distance(word, key);
    if (d < best) {
      best = d, choice = key, tie = false;
    } else if (d == best && key != choice) {
      tie = true;
    }
  }
  return best <= allowed && !tie ? choice : std::string();
}

int edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions, adjacent swaps.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::vector<Token> lex_english(std::string_view text, const Lexicon& lexicon,
                               const SpellIndex& spelling,
                               std::map<std::string, std::string>* corrected) {
  std::vector<std::string> words = split_words(text, true);
  if (words.size() > kMaxWords) words.resize(kMaxWords);
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < words.size()) {
    if (words[i] == ".") {
      Token t = unknown_token(".");
      t.boundary = true;
      t.known = true;
      out.push_back(t);
      ++i;
      continue;
    }
    if (all_digits(words[i])) {
      Token t = unknown_token(words[i]);
      t.known = true;
      t.word_class = WordClass::Number;
      t.value = words[i].size() <= 6 ? std::to_string(std::stoi(words[i])) : "999999";
      out.push_back(t);
      ++i;
      continue;
    }
    std::size_t clause_end = i;
    while (clause_end < words.size() && words[clause_end] != "." &&
           clause_end - i < lexicon.max_phrase_length())
      ++clause_end;
    bool found = false;
    // Longest phrase first; the last word may be a plural.
    for (std::size_t len = clause_end - i; len >= 1 && !found; --len) {
      const std::string key = join_words(words, i, i + len);
      if (auto entries = lexicon.find(key); !entries.empty()) {
        out.push_back(make_token(key, key, entries, false));
        found = true;
      } else {
        for (const auto& singular : lexicon.singular_candidates(key)) {
          auto nouns = lexicon.find(singular);
          std::erase_if(nouns, [](const LexEntry* e) { return !pluralisable(e->word_class); });
          if (nouns.empty()) continue;
          out.push_back(make_token(key, singular, nouns, true));
          found = true;
          break;
        }
      }
      if (found) i += len;
    }
    if (found) continue;
    // A misspelling: the one lexicon word within a small edit distance.
    const std::string fix = spelling.correct(words[i]);
    if (!fix.empty()) {
      std::vector<Token> fixed = lex_english(fix, lexicon, spelling, nullptr);
      if (fixed.size() == 1 && fixed.front().known) {
        fixed.front().surface = words[i];
        if (corrected) (*corrected)[words[i]] = fix;
        out.push_back(fixed.front());
        ++i;
        continue;
      }
    }
    out.push_back(unknown_token(words[i]));
    ++i;
  }
  // "twenty one" -> 21
  for (std::size_t k = 0; k + 1 < out.size(); ++k) {
    if (out[k].word_class != WordClass::Number || out[k + 1].word_class != WordClass::Number ||
        !out[k].known || !out[k + 1].known)
      continue;
    const int tens = std::stoi(out[k].value), units = std::stoi(out[k + 1].value);
    if (tens >= 20 && tens % 10 == 0 && tens <= 90 && units >= 1 && units <= 9) {
      out[k].value = std::to_string(tens + units);
      out[k].surface += " " + out[k + 1].surface;
      out.erase(out.begin() + static_cast<long>(k) + 1);
    }
  }
  return out;
}

int parse_number_zh(std::u32string_view text) {
  if (text.empty() || text.size() > 8) return -1;
  long total = 0, section = 0, digit = -1;
  for (char32_t c : text) {
    const auto pos = std::u32string_view(U"零〇一二两三四五六七八九").find(c);
    if (pos != std::u32string_view::npos) {
      static constexpr int kValue[] = {0, 0, 1, 2, 2, 3, 4, 5, 6, 7, 8, 9};
      digit = kValue[pos];
      continue;
    }
    long unit = 0;
    if (c == U'十')
      unit = 10;
    else if (c == U'百')
      unit = 100;
    else if (c == U'千')
      unit = 1000;
    else if (c == U'万')
      unit = 10000;
    else if (c >= U'0' && c <= U'9') {
      digit = c - U'0';
      continue;
    } else {
      return -1;
    }
    if (unit == 10000) {
      total = (total + section + std::max(digit, 0L)) * 10000;
      section = 0;
    } else {
      section += (digit < 0 ? 1 : digit) * unit;  // 十二: a bare 十 means one ten
    }
    digit = -1;
  }
  return static_cast<int>(total + section + std::max(digit, 0L));
}

std::vector<std::string> segment_forward(std::u32string_view text, const Lexicon& lexicon) {
  std::vector<std::string> out;
  std::size_t i = 0;
  const std::size_t max = lexicon.max_phrase_length();
  while (i < text.size()) {
    std::size_t take = 1;
    for (std::size_t len = std::min(max, text.size() - i); len >= 2; --len) {
      if (in_lexicon(lexicon, text.substr(i, len))) {
        take = len;
        break;
      }
    }
    if (const std::size_t run = numeral_run(text, i); run > take) take = run;
    out.push_back(encode_utf8(text.substr(i, take)));
    i += take;
  }
  return out;
}

std::vector<std::string> segment_backward(std::u32string_view text, const Lexicon& lexicon) {
  std::vector<std::string> out;
  std::size_t end = text.size();
  const std::size_t max = lexicon.max_phrase_length();
  while (end > 0) {
    std::size_t take = 1;
    for (std::size_t len = std::min(max, end); len >= 2; --len) {
      if (in_lexicon(lexicon, text.substr(end - len, len))) {
        take = len;
        break;
      }
    }
    const std::size_t run = numeral_run_back(text, end);
    if (run > take) take = run;
    out.push_back(encode_utf8(text.substr(end - take, take)));
    end -= take;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<std::string> segment(std::u32string_view text, const Lexicon& lexicon) {
  auto forward = segment_forward(text, lexicon);
  auto backward = segment_backward(text, lexicon);
  if (forward.size() != backward.size())
    return forward.size() < backward.size() ? forward : backward;
  auto singles = [&](const std::vector<std::string>& words) {
    return std::count_if(words.begin(), words.end(), [&](const std::string& w) {
      return utf8_length(w) == 1 && lexicon.find(w).empty();
    });
  };
  return singles(forward) < singles(backward) ? forward : backward;
}

std::vector<Token> lex_chinese(std::string_view text, const Lexicon& zh, const Lexicon& en,
                               const SpellIndex& en_spelling,
                               std::map<std::string, std::string>* corrected) {
  std::vector<Token> out;
  const std::u32string chars = decode_utf8(text);
  std::size_t i = 0;
  while (i < chars.size() && out.size() < kMaxWords) {
    std::size_t j = i;
    const bool cjk = is_cjk(chars[i]);
    while (j < chars.size() && is_cjk(chars[j]) == cjk) ++j;
    const std::u32string_view run(chars.data() + i, j - i);
    if (cjk) {
      for (const auto& word : segment(run, zh)) {
        if (auto entries = zh.find(word); !entries.empty()) {
          out.push_back(make_token(word, word, entries, false));
        } else if (const int n = parse_number_zh(decode_utf8(word)); n >= 0) {
          Token t = unknown_token(word);
          t.known = true;
          t.word_class = WordClass::Number;
          t.value = std::to_string(n);
          out.push_back(t);
        } else {
          out.push_back(unknown_token(word));
        }
      }
    } else {
      // Latin words inside Chinese text are read with the English lexicon (same values).
      for (auto& t : lex_english(encode_utf8(run), en, en_spelling, corrected)) out.push_back(t);
    }
    i = j;
  }
  return out;
}

}  // namespace sortcell::understanding
