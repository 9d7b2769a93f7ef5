#include "lexer.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace sortcell::robot_language {
namespace {

struct Keyword {
  const char* word;
  TokenType type;
};
constexpr std::array kKeywords{
    Keyword{"INIT", TokenType::Init},   Keyword{"BEGIN", TokenType::Begin},
    Keyword{"TIMER", TokenType::Timer}, Keyword{"HAND", TokenType::Hand},
    Keyword{"ON", TokenType::On},       Keyword{"OFF", TokenType::Off},
    Keyword{"MOVEP", TokenType::MoveP}, Keyword{"MOVEL", TokenType::MoveL},
    Keyword{"MOVEJ", TokenType::MoveJ}, Keyword{"PAUSE", TokenType::Pause},
    Keyword{"END", TokenType::End},     Keyword{"B", TokenType::B},
    Keyword{"I", TokenType::I},         Keyword{"P", TokenType::P},
    Keyword{"J", TokenType::J},         Keyword{"X", TokenType::X},
    Keyword{"Y", TokenType::Y},         Keyword{"Z", TokenType::Z},
    Keyword{"SET", TokenType::Set},     Keyword{"CLEAR", TokenType::Clear},
    Keyword{"CREAT", TokenType::Creat}, Keyword{"ADD", TokenType::Add},
    Keyword{"SUB", TokenType::Sub},     Keyword{"INC", TokenType::Inc},
    Keyword{"DEC", TokenType::Dec},     Keyword{"YAW", TokenType::Yaw},
    Keyword{"V", TokenType::V},
};

bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == '\f'; }
bool ends_word(char c) { return is_space(c) || c == '#'; }

bool equals_upper(std::string_view word, const char* keyword) {
  std::size_t i = 0;
  for (; i < word.size() && keyword[i]; ++i) {
    if (std::toupper(static_cast<unsigned char>(word[i])) != keyword[i]) return false;
  }
  return i == word.size() && keyword[i] == '\0';
}

// Classifies a word the state machine read as an identifier (Step 2 of the paper).
void classify_word(Token& t) {
  for (const auto& k : kKeywords) {
    if (equals_upper(t.text, k.word)) {
      t.type = k.type;
      return;
    }
  }
  // A numbered variable: one of B I P J followed by digits (P3, J12).
  const char kind = static_cast<char>(std::toupper(static_cast<unsigned char>(t.text[0])));
  bool numbered = t.text.size() >= 2 && t.text.size() <= 7;
  for (std::size_t i = 1; numbered && i < t.text.size(); ++i) numbered = is_digit(t.text[i]);
  if (numbered && (kind == 'B' || kind == 'I' || kind == 'P' || kind == 'J')) {
    t.type = kind == 'B'   ? TokenType::B
             : kind == 'I' ? TokenType::I
             : kind == 'P' ? TokenType::P
                           : TokenType::J;
    t.index = std::strtol(std::string(t.text.substr(1)).c_str(), nullptr, 10);
    return;
  }
  t.type = TokenType::Id;
}

// A signed decimal: [+-] digits [. digits] or [+-] . digits.
void classify_number(Token& t) {
  const std::string_view s = t.text;
  std::size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  std::size_t digits = 0, dots = 0;
  for (std::size_t k = i; k < s.size(); ++k) {
    if (is_digit(s[k])) {
      ++digits;
    } else if (s[k] == '.') {
      ++dots;
    } else {
      t.type = TokenType::Invalid;
      t.problem =
          "bad number '" + std::string(s) + "': a number has only digits, one '.' and a sign";
      return;
    }
  }
  if (digits == 0 || dots > 1) {
    t.type = TokenType::Invalid;
    t.problem = "bad number '" + std::string(s) + "'";
    return;
  }
  const double v = std::strtod(std::string(s).c_str(), nullptr);
  if (!std::isfinite(v) || std::abs(v) > 1e9) {
    t.type = TokenType::Invalid;
    t.problem = "number '" + std::string(s.substr(0, 24)) + (s.size() > 24 ? "...'" : "'") +
                " is out of range (at most 1e9 in size)";
    return;
  }
  t.type = TokenType::Num;
  t.number = v;
}

}  // namespace

const char* describe(TokenType type) {
  switch (type) {
    case TokenType::EndFile:
      return "end of file";
    case TokenType::EndLine:
      return "end of line";
    case TokenType::Invalid:
      return "invalid word";
    case TokenType::Id:
      return "identifier";
    case TokenType::Num:
      return "number";
    default:
      break;
  }
  for (const auto& k : kKeywords) {
    if (k.type == type) return k.word;
  }
  return "?";
}

bool is_variable(TokenType type) {
  return type == TokenType::B || type == TokenType::I || type == TokenType::P ||
         type == TokenType::J;
}

std::vector<Token> lex_line(std::string_view line) {
  std::vector<Token> tokens;
  std::size_t pos = 0;
  while (true) {
    // START: skip blanks; decide the state from the first character (Step 1).
    LexState state = LexState::Start;
    while (pos < line.size() && is_space(line[pos])) ++pos;
    if (pos >= line.size() || line[pos] == '#') break;
    const std::size_t begin = pos;
    const char c = line[pos];
    if (is_letter(c)) {
      state = LexState::InId;
    } else if (is_digit(c) || c == '+' || c == '-' || c == '.') {
      state = LexState::InNum;
    } else if (c == '_') {
      state = LexState::InPoint;
    } else {
      Token t;
      t.column = static_cast<int>(begin + 1);
      const auto byte = static_cast<unsigned char>(c);
      char buf[48];
      if (std::isprint(byte)) {
        std::snprintf(buf, sizeof buf, "unexpected character '%c'", c);
      } else {
        std::snprintf(buf, sizeof buf, "unexpected byte 0x%02x (not program text)", byte);
      }
      t.problem = buf;
      t.text = line.substr(begin, 1);
      tokens.push_back(std::move(t));
      ++pos;
      continue;
    }
    const LexState first = state;
    bool foreign = false;  // a character no word may hold
    while (state != LexState::Done) {
      ++pos;
      if (pos >= line.size() || ends_word(line[pos])) {
        state = LexState::Done;
        break;
      }
      const char ch = line[pos];
      if (state == LexState::InNum) continue;  // classified as a whole below
      if (ch == '_') {
        state = LexState::InPoint;
      } else if (is_letter(ch) || is_digit(ch)) {
        state = LexState::InId;
      } else {
        foreign = true;
      }
    }
    Token t;
    t.column = static_cast<int>(begin + 1);
    t.text = line.substr(begin, pos - begin);
    if (t.text.size() > kMaxWordLength) {
      t.problem = "word of " + std::to_string(t.text.size()) + " characters is too long (at most " +
                  std::to_string(kMaxWordLength) + ")";
    } else if (first == LexState::InNum) {
      classify_number(t);
    } else if (foreign) {
      t.problem.append("'").append(t.text).append("' is not a word of the language");
    } else if (first == LexState::InPoint) {
      t.type = TokenType::Id;  // a name starting with an underscore
    } else {
      classify_word(t);
    }
    tokens.push_back(std::move(t));
  }
  Token end;
  end.type = TokenType::EndLine;
  end.column =
      tokens.empty() ? 1 : tokens.back().column + static_cast<int>(tokens.back().text.size());
  tokens.push_back(end);
  return tokens;
}

}  // namespace sortcell::robot_language
