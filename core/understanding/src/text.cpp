#include "text.hpp"

#include <algorithm>
#include <array>

#include "sortcell/understanding/lexicon.hpp"

namespace sortcell::understanding {

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b = static_cast<unsigned char>(text[i]);
    int length = 0;
    char32_t c = 0;
    if (b < 0x80) {
      length = 1, c = b;
    } else if ((b & 0xE0) == 0xC0) {
      length = 2, c = b & 0x1F;
    } else if ((b & 0xF0) == 0xE0) {
      length = 3, c = b & 0x0F;
    } else if ((b & 0xF8) == 0xF0) {
      length = 4, c = b & 0x07;
    } else {
      ++i;  // a stray continuation byte or an invalid lead byte
      continue;
    }
    if (i + length > text.size()) break;
    bool valid = true;
    for (int k = 1; k < length; ++k) {
      const auto cb = static_cast<unsigned char>(text[i + k]);
      if ((cb & 0xC0) != 0x80) {
        valid = false;
        break;
      }
      c = (c << 6) | (cb & 0x3F);
    }
    // Overlong forms, surrogates and values past U+10FFFF are not characters.
    static constexpr std::array<char32_t, 5> kMin{0, 0, 0x80, 0x800, 0x10000};
    if (!valid || c < kMin[length] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
      ++i;
      continue;
    }
    out.push_back(c);
    i += length;
  }
  return out;
}

std::string encode_utf8(std::u32string_view text) {
  std::string out;
  for (char32_t c : text) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

bool is_cjk(char32_t c) {
  return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x20000 && c <= 0x2FA1F) || c == 0x3007;
}

std::size_t utf8_length(std::string_view text) { return decode_utf8(text).size(); }

std::string lower_ascii(std::string_view text) {
  std::string out(text);
  for (char& ch : out)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return out;
}

bool is_clause_punct(char32_t c) {
  switch (c) {
    case '.':
    case ',':
    case ';':
    case ':':
    case '!':
    case '?':
    case 0x3002:
    case 0xFF0C:
    case 0x3001:
    case 0xFF1B:
    case 0xFF1A:
    case 0xFF01:
    case 0xFF1F:
    case 0x2026:
      return true;
    default:
      return false;
  }
}

bool is_word_char(char32_t c) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  if (c == '\'' || c == 0x2019) return true;
  // Latin letters with accents and other alphabets; not CJK, not symbols or punctuation.
  return c >= 0xC0 && c != 0xD7 && c != 0xF7 && c < 0x2000 && !is_cjk(c);
}

namespace {

bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }

void expand_contraction(std::string word, std::vector<std::string>& out) {
  auto ends = [&](std::string_view s) {
    return word.size() > s.size() && word.compare(word.size() - s.size(), s.size(), s) == 0;
  };
  auto cut = [&](std::size_t n) { return word.substr(0, word.size() - n); };
  static const std::array<std::string_view, 10> kIs{"what",  "that", "it",  "there", "here",
                                                    "where", "who",  "how", "he",    "she"};
  if (word == "let's") {
    out.insert(out.end(), {"let", "us"});
  } else if (word == "won't" || word == "can't") {
    out.insert(out.end(), {word == "won't" ? "will" : "can", "not"});
  } else if (ends("n't")) {
    out.insert(out.end(), {cut(3), "not"});
  } else if (ends("'re")) {
    out.insert(out.end(), {cut(3), "are"});
  } else if (ends("'ll")) {
    out.insert(out.end(), {cut(3), "will"});
  } else if (ends("'ve")) {
    out.insert(out.end(), {cut(3), "have"});
  } else if (ends("'m")) {
    out.insert(out.end(), {cut(2), "am"});
  } else if (ends("'d")) {
    out.insert(out.end(), {cut(2), "would"});
  } else if (ends("'s")) {
    const std::string base = cut(2);
    out.push_back(base);
    if (std::find(kIs.begin(), kIs.end(), base) != kIs.end()) out.push_back("is");
  } else {
    word.erase(std::remove(word.begin(), word.end(), '\''), word.end());
    if (!word.empty()) out.push_back(word);
  }
}

}  // namespace

std::vector<std::string> split_words(std::string_view text, bool keep_boundaries) {
  std::vector<std::string> out;
  std::u32string word;
  auto flush = [&] {
    if (word.empty()) return;
    std::string utf8 = lower_ascii(encode_utf8(word));
    word.clear();
    // Trim apostrophes used as quotes.
    while (!utf8.empty() && utf8.front() == '\'') utf8.erase(utf8.begin());
    while (!utf8.empty() && utf8.back() == '\'') utf8.pop_back();
    if (!utf8.empty()) expand_contraction(std::move(utf8), out);
  };
  for (char32_t c : decode_utf8(text)) {
    if (c == 0x2019) c = '\'';
    if (is_word_char(c)) {
      // "3apples" -> "3", "apples": digits and letters are separate words.
      if (!word.empty() && is_digit(c) != is_digit(word.back()) && word.back() != '\'') flush();
      word.push_back(c);
      continue;
    }
    flush();
    if (keep_boundaries && is_clause_punct(c) && (out.empty() || out.back() != "."))
      out.push_back(".");
  }
  flush();
  return out;
}

std::string join_words(const std::vector<std::string>& words, std::size_t begin, std::size_t end) {
  std::string out;
  end = std::min(end, words.size());
  for (std::size_t i = begin; i < end; ++i) {
    if (i > begin) out += ' ';
    out += words[i];
  }
  return out;
}

}  // namespace sortcell::understanding
