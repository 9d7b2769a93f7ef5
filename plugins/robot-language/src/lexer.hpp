// Word segmentation and matching of the robot language: the paper's state
// machine (START, INID, INNUM, INPOINT, DONE) over one line, yielding tokens of
// its word library.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sortcell::robot_language {

// The paper's Tokentype, plus YAW and V (orientation and speed, this project's additions).
enum class TokenType {
  EndFile,
  EndLine,
  Invalid,
  Init,
  Begin,
  Timer,
  Hand,
  On,
  Off,
  MoveP,
  MoveL,
  MoveJ,
  Pause,
  End,
  B,
  I,
  P,
  J,
  X,
  Y,
  Z,
  Set,
  Clear,
  Creat,
  Add,
  Sub,
  Inc,
  Dec,
  Id,
  Num,
  Yaw,
  V,
};

// The word a token type stands for ("MOVEL", "number", "end of line").
const char* describe(TokenType type);

enum class LexState { Start, InId, InNum, InPoint, Done };

struct Token {
  TokenType type = TokenType::Invalid;
  std::string_view text;  // into the line
  int column = 1;         // 1-based
  double number = 0.0;    // Num
  long index = -1;        // B/I/P/J with a number (P3 -> 3); -1 for the bare letter
  std::string problem;    // Invalid: why
};

inline constexpr std::size_t kMaxWordLength = 64;

// Splits one line (without its line break). A comment (# to the end) ends the
// line. The result always ends with an EndLine token.
std::vector<Token> lex_line(std::string_view line);

bool is_variable(TokenType type);  // B I P J

}  // namespace sortcell::robot_language
