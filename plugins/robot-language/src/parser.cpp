#include "parser.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "lexer.hpp"

namespace sortcell::robot_language {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr long long kIntMax = 2147483647LL;

// A problem on the line being parsed; caught per line, never leaves the parser.
struct LineError {
  int column;
  std::string message;
};

enum class Phase { BeforeInit, Initialised, Body, Ended };

struct Variable {
  TokenType kind = TokenType::I;
  bool set = false;
  int created_line = 0;
  long long scalar = 0;                             // B, I
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // P
  double yaw = 0.0;                                 // P (rad)
  std::vector<double> joints;                       // J (rad)
};

const char* kind_phrase(TokenType kind) {
  switch (kind) {
    case TokenType::B:
      return "a byte";
    case TokenType::I:
      return "an integer";
    case TokenType::P:
      return "a position";
    case TokenType::J:
      return "a joint position";
    default:
      return "?";
  }
}

const char* usage(TokenType command) {
  switch (command) {
    case TokenType::Init:
      return "INIT";
    case TokenType::Begin:
      return "BEGIN";
    case TokenType::End:
      return "END";
    case TokenType::Pause:
      return "PAUSE";
    case TokenType::Timer:
      return "TIMER seconds | TIMER I1";
    case TokenType::Hand:
      return "HAND ON | HAND OFF";
    case TokenType::MoveP:
      return "MOVEP P1 [V percent] | MOVEP X x Y y Z z [YAW deg] [V percent]";
    case TokenType::MoveL:
      return "MOVEL P1 [V m/s] | MOVEL X x Y y Z z [YAW deg] [V m/s]";
    case TokenType::MoveJ:
      return "MOVEJ J1 [V percent] | MOVEJ q1 q2 ... (degrees) [V percent]";
    case TokenType::Creat:
      return "CREAT B1 | CREAT I1 | CREAT P1 | CREAT J1";
    case TokenType::Set:
      return "SET var value (SET I1 5, SET P1 X x Y y Z z [YAW deg], SET P2 P1)";
    case TokenType::Clear:
      return "CLEAR var";
    case TokenType::Add:
      return "ADD var value (ADD I1 2, ADD P1 Z 0.1, ADD P1 P2)";
    case TokenType::Sub:
      return "SUB var value (SUB I1 2, SUB P1 Z 0.1, SUB P1 P2)";
    case TokenType::Inc:
      return "INC I1 | INC B1";
    case TokenType::Dec:
      return "DEC I1 | DEC B1";
    default:
      return "";
  }
}

std::string name_of(const Token& t) {
  return std::string(t.text.empty() ? describe(t.type) : t.text);
}
std::string quoted(const Token& t) {
  if (t.type == TokenType::EndLine) return "end of line";
  std::string q = "'";
  return q.append(t.text).append("'");
}

// Optional coordinates of a partial position (ADD P1 Z 0.1).
struct Coordinates {
  std::optional<double> x, y, z, yaw;
  bool any() const { return x || y || z || yaw; }
};

class Parser {
 public:
  Parser(const std::string& file, const ParseLimits& limits) : file_(file), limits_(limits) {}

  ParsedProgram run(std::string_view source) {
    ParsedProgram out;
    if (const auto nul = source.find('\0'); nul != std::string_view::npos) {
      const auto [line, column] = position_of(source, nul);
      report(line, column, "the file holds binary data (a NUL byte): it is not a program");
      out.diagnostics = std::move(diagnostics_);
      return out;
    }
    std::size_t start = 0;
    int line_no = 0;
    while (start < source.size() && !stopped_) {
      std::size_t end = source.find('\n', start);
      if (end == std::string_view::npos) end = source.size();
      std::string_view line = source.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      ++line_no;
      last_line_ = line_no;
      last_column_ = static_cast<int>(line.size()) + 1;
      parse_line(line, line_no);
      start = end + 1;
    }
    out.line_count = line_no;
    if (!stopped_) finish();
    out.instructions = std::move(instructions_);
    out.diagnostics = std::move(diagnostics_);
    return out;
  }

 private:
  static std::pair<int, int> position_of(std::string_view source, std::size_t offset) {
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < offset; ++i) {
      if (source[i] == '\n') ++line, line_start = i + 1;
    }
    return {line, static_cast<int>(offset - line_start) + 1};
  }

  void report(int line, int column, std::string message) {
    if (stopped_) return;
    if (diagnostics_.size() >= limits_.max_diagnostics) {
      diagnostics_.push_back(
          {file_, line, column,
           "too many errors (" + std::to_string(limits_.max_diagnostics) + "); stopping here"});
      stopped_ = true;
      return;
    }
    diagnostics_.push_back({file_, line, column, std::move(message)});
  }

  void parse_line(std::string_view line, int line_no) {
    if (line.size() > limits_.max_line_length) {
      report(line_no, 1,
             "line of " + std::to_string(line.size()) + " characters is too long (at most " +
                 std::to_string(limits_.max_line_length) + ")");
      return;
    }
    tokens_ = lex_line(line);
    pos_ = 0;
    line_ = line_no;
    if (tokens_.front().type == TokenType::EndLine) return;  // blank or comment
    for (const auto& t : tokens_) {
      if (t.type == TokenType::Invalid) {
        report(line_no, t.column, t.problem);
        return;
      }
    }
    try {
      statement(line);
    } catch (const LineError& e) {
      report(line_no, e.column, e.message);
    }
  }

  // ----- token cursor -----
  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() {
    const Token& t = tokens_[pos_];
    if (t.type != TokenType::EndLine) ++pos_;
    return t;
  }
  [[noreturn]] void fail(const Token& at, std::string message) const {
    throw LineError{at.column, std::move(message)};
  }
  void expect_end(TokenType command) {
    const Token& t = peek();
    if (t.type == TokenType::EndLine) return;
    fail(t, std::string("unexpected ") + quoted(t) + ": too many operands for " +
                describe(command) + " (expected " + usage(command) + ")");
  }
  double number(const char* after, TokenType command) {
    const Token& t = next();
    if (t.type == TokenType::Num) return t.number;
    fail(t, std::string("expected a number after ") + after + ", found " + quoted(t) +
                " (expected " + usage(command) + ")");
  }

  // ----- variables -----
  std::string var_name(const Token& t) const { return name_of(t); }

  Variable& lookup(const Token& t, bool need_value) {
    if (t.index < 0) {
      fail(t, std::string("a variable needs a number: ") + describe(t.type) + "1, " +
                  describe(t.type) + "2, ...");
    }
    auto it = vars_.find({t.type, t.index});
    if (it == vars_.end()) {
      fail(t,
           "undefined variable " + var_name(t) + " (create it first: CREAT " + var_name(t) + ")");
    }
    if (need_value && !it->second.set) {
      fail(t, var_name(t) + " has no value yet (created at line " +
                  std::to_string(it->second.created_line) + "; SET it first)");
    }
    return it->second;
  }

  [[noreturn]] void mismatch(const Token& at, const std::string& needs) const {
    std::string found;
    if (is_variable(at.type)) {
      found = var_name(at) + ", " + kind_phrase(at.type);
    } else if (at.type == TokenType::Num) {
      found = "the number " + std::string(at.text);
    } else {
      found = quoted(at);
    }
    fail(at, "type mismatch: " + needs + ", found " + found);
  }

  Coordinates coordinates(TokenType command) {
    Coordinates c;
    while (true) {
      const Token& word = peek();
      std::optional<double>* slot = nullptr;
      double bound = limits_.max_coordinate;
      switch (word.type) {
        case TokenType::X:
          slot = &c.x;
          break;
        case TokenType::Y:
          slot = &c.y;
          break;
        case TokenType::Z:
          slot = &c.z;
          break;
        case TokenType::Yaw:
          slot = &c.yaw, bound = 360.0;
          break;
        default:
          return c;
      }
      next();
      if (*slot) fail(word, std::string(describe(word.type)) + " is given twice");
      const Token& value_token = peek();
      const double v = number(describe(word.type), command);
      if (std::abs(v) > bound) {
        fail(value_token, std::string(describe(word.type)) + " " + std::string(value_token.text) +
                              " is out of range (at most " +
                              std::to_string(static_cast<int>(bound)) +
                              (word.type == TokenType::Yaw ? " degrees)" : " m from the base)"));
      }
      *slot = word.type == TokenType::Yaw ? v * kDegree : v;
    }
  }

  // A full position: a P variable with a value, or X Y Z [YAW] (in any order).
  std::pair<Eigen::Vector3d, double> position(TokenType command) {
    const Token& t = peek();
    const std::string needs =
        std::string(describe(command)) + " needs a position (a P variable or X Y Z)";
    if (t.type == TokenType::P) {
      next();
      const Variable& v = lookup(t, true);
      return {v.point, v.yaw};
    }
    if (t.type == TokenType::EndLine) {
      fail(t, std::string("missing operand: ") + needs + " (expected " + usage(command) + ")");
    }
    if (t.type != TokenType::X && t.type != TokenType::Y && t.type != TokenType::Z &&
        t.type != TokenType::Yaw) {
      mismatch(t, needs);
    }
    const Coordinates c = coordinates(command);
    for (auto [value, word] : {std::pair{c.x, "X"}, std::pair{c.y, "Y"}, std::pair{c.z, "Z"}}) {
      if (!value) {
        fail(peek(), std::string("missing ") + word + ": a position needs X, Y and Z (expected " +
                         usage(command) + ")");
      }
    }
    return {Eigen::Vector3d(*c.x, *c.y, *c.z), c.yaw.value_or(0.0)};
  }

  std::vector<double> joint_values(TokenType command) {
    const Token& t = peek();
    const std::string needs = std::string(describe(command)) +
                              " needs a joint position (a J variable or " +
                              std::to_string(limits_.joint_count) + " numbers in degrees)";
    if (t.type == TokenType::J) {
      next();
      return lookup(t, true).joints;
    }
    if (t.type != TokenType::Num) {
      if (t.type == TokenType::EndLine) {
        fail(t, "missing operand: " + needs + " (expected " + usage(command) + ")");
      }
      mismatch(t, needs);
    }
    std::vector<double> q;
    while (peek().type == TokenType::Num) {
      const Token& n = next();
      if (std::abs(n.number) > 3600.0) {
        fail(n, "joint value " + std::string(n.text) + " is out of range (at most 3600 degrees)");
      }
      q.push_back(n.number * kDegree);
    }
    if (q.size() != limits_.joint_count) {
      fail(t, std::string(describe(command)) + " expects " + std::to_string(limits_.joint_count) +
                  " joint values (degrees), found " + std::to_string(q.size()));
    }
    return q;
  }

  std::optional<double> speed(TokenType command) {
    if (peek().type != TokenType::V) return std::nullopt;
    next();
    const Token& t = peek();
    const double v = number("V", command);
    const bool linear = command == TokenType::MoveL;
    const double max = linear ? 2.0 : 100.0;
    if (!(v > 0.0) || v > max) {
      fail(t,
           std::string("speed V ") + std::string(t.text) + " is out of range: " +
               (linear ? "0 < V <= 2 m/s for MOVEL" : "0 < V <= 100 percent of the joint speed"));
    }
    return v;
  }

  long long integral(const Token& t, const Variable& target) {
    if (t.type == TokenType::Num) {
      if (t.number != std::floor(t.number)) {
        mismatch(t, "the variable is " + std::string(kind_phrase(target.kind)) +
                        " and needs a whole number");
      }
      return static_cast<long long>(t.number);
    }
    if (t.type == TokenType::B || t.type == TokenType::I) return lookup(t, true).scalar;
    if (t.type == TokenType::EndLine) fail(t, "missing operand: expected a value");
    mismatch(t, "the variable is " + std::string(kind_phrase(target.kind)));
  }

  void store_scalar(const Token& at, Variable& v, const std::string& name, long long value) {
    const bool byte = v.kind == TokenType::B;
    if (byte && (value < 0 || value > 255)) {
      fail(at, name + " would become " + std::to_string(value) + ", out of a byte's range 0..255");
    }
    if (!byte && (value < -kIntMax || value > kIntMax)) {
      fail(at, name + " would become " + std::to_string(value) + ", out of an integer's range");
    }
    v.scalar = value;
    v.set = true;
  }

  // ----- statements: the switch over the first word -----
  void statement(std::string_view line) {
    const Token& first = next();
    const TokenType command = first.type;
    Instruction ins;
    ins.line = line_;
    ins.text = std::string(line.substr(first.column - 1));
    if (const auto hash = ins.text.find('#'); hash != std::string::npos) ins.text.resize(hash);
    while (!ins.text.empty() && (ins.text.back() == ' ' || ins.text.back() == '\t'))
      ins.text.pop_back();

    switch (command) {
      case TokenType::Init:
        if (phase_ != Phase::BeforeInit)
          fail(first,
               "INIT again: the program was initialised at line " + std::to_string(init_line_));
        phase_ = Phase::Initialised, init_line_ = line_;
        expect_end(command);
        ins.kind = Instruction::Kind::Init;
        break;
      case TokenType::Begin:
        if (phase_ == Phase::Ended || phase_ == Phase::Body) {
          fail(first, "BEGIN again: the body began at line " + std::to_string(begin_line_));
        }
        if (phase_ == Phase::BeforeInit) {
          report(line_, first.column, "BEGIN before INIT: a program starts with INIT");
        }
        phase_ = Phase::Body, begin_line_ = line_;  // carry on as if INIT were there
        expect_end(command);
        ins.kind = Instruction::Kind::Begin;
        break;
      case TokenType::End:
        if (phase_ != Phase::Body) fail(first, "END without BEGIN");
        phase_ = Phase::Ended;
        expect_end(command);
        ins.kind = Instruction::Kind::End;
        break;
      case TokenType::Pause:
        expect_end(command);
        in_body(first);
        ins.kind = Instruction::Kind::Pause;
        break;
      case TokenType::Timer: {
        const Token& t = peek();
        double s = 0;
        if (t.type == TokenType::Num) {
          s = next().number;
        } else if (t.type == TokenType::I || t.type == TokenType::B) {
          next();
          s = static_cast<double>(lookup(t, true).scalar);
        } else if (t.type == TokenType::EndLine) {
          fail(t, std::string("missing operand: TIMER needs a duration (expected ") +
                      usage(command) + ")");
        } else {
          mismatch(t, "TIMER needs a duration in seconds (a number, an I or a B variable)");
        }
        if (s < 0 || s > limits_.max_timer) {
          char shown[32];
          std::snprintf(shown, sizeof shown, "%g", s);  // 1e+300, not 300 digits
          fail(t, "TIMER " + std::string(shown) + " s is out of range (0 to " +
                      std::to_string(static_cast<int>(limits_.max_timer)) + " s)");
        }
        expect_end(command);
        in_body(first);
        ins.kind = Instruction::Kind::Timer, ins.seconds = s;
        break;
      }
      case TokenType::Hand: {
        const Token& t = next();
        if (t.type != TokenType::On && t.type != TokenType::Off) {
          fail(t, "HAND expects ON or OFF, found " + quoted(t));
        }
        expect_end(command);
        in_body(first);
        ins.kind = Instruction::Kind::Hand, ins.close = t.type == TokenType::On;
        break;
      }
      case TokenType::MoveP:
      case TokenType::MoveL: {
        ins.column = peek().column;
        auto [point, yaw] = position(command);
        ins.speed = speed(command);
        expect_end(command);
        in_body(first);
        ins.kind =
            command == TokenType::MoveP ? Instruction::Kind::MoveP : Instruction::Kind::MoveL;
        ins.point = point, ins.yaw = yaw;
        break;
      }
      case TokenType::MoveJ:
        ins.column = peek().column;
        ins.joints = joint_values(command);
        ins.speed = speed(command);
        expect_end(command);
        in_body(first);
        ins.kind = Instruction::Kind::MoveJ;
        break;
      case TokenType::Creat: {
        const Token& t = next();
        if (!is_variable(t.type)) {
          fail(t, std::string("CREAT expects a variable, found ") + quoted(t) + " (expected " +
                      usage(command) + ")");
        }
        if (t.index < 0) lookup(t, false);  // reports the missing number
        expect_end(command);
        not_after_end(first);
        auto [it, fresh] = vars_.try_emplace({t.type, t.index});
        if (!fresh) {
          fail(t, var_name(t) + " is already created (at line " +
                      std::to_string(it->second.created_line) + ")");
        }
        it->second.kind = t.type;
        it->second.created_line = line_;
        return;
      }
      case TokenType::Set:
        set_or_arith(first, command, 0);
        return;
      case TokenType::Add:
        set_or_arith(first, command, +1);
        return;
      case TokenType::Sub:
        set_or_arith(first, command, -1);
        return;
      case TokenType::Clear: {
        const Token& t = next();
        if (!is_variable(t.type))
          fail(t, std::string("CLEAR expects a variable, found ") + quoted(t));
        Variable& v = lookup(t, false);
        expect_end(command);
        not_after_end(first);
        v.scalar = 0, v.point.setZero(), v.yaw = 0;
        v.joints.assign(limits_.joint_count, 0.0);
        v.set = true;
        return;
      }
      case TokenType::Inc:
      case TokenType::Dec: {
        const Token& t = next();
        if (t.type == TokenType::EndLine)
          fail(t, std::string("missing operand (expected ") + usage(command) + ")");
        if (t.type != TokenType::I && t.type != TokenType::B) {
          mismatch(t, std::string(describe(command)) + " needs an I or a B variable");
        }
        Variable& v = lookup(t, true);
        expect_end(command);
        not_after_end(first);
        store_scalar(t, v, var_name(t), v.scalar + (command == TokenType::Inc ? 1 : -1));
        return;
      }
      case TokenType::Num:
        fail(first,
             "a statement starts with a command, found the number " + std::string(first.text));
      default:
        if (is_variable(command) || command == TokenType::Id) {
          fail(first, "unknown command '" + std::string(first.text) +
                          "' (expected INIT, BEGIN, END, PAUSE, TIMER, HAND, MOVEP, MOVEL, MOVEJ, "
                          "CREAT, SET, CLEAR, ADD, SUB, INC or DEC)");
        }
        fail(first, "a statement cannot start with " + quoted(first));
    }
    if (instructions_.size() >= limits_.max_statements) {
      report(line_, 1,
             "the program has more than " + std::to_string(limits_.max_statements) +
                 " executable statements; split it into smaller programs");
      stopped_ = true;
      return;
    }
    instructions_.push_back(std::move(ins));
  }

  void in_body(const Token& command) const {
    if (phase_ == Phase::Body) return;
    fail(command,
         std::string(describe(command.type)) +
             (phase_ == Phase::Ended ? " after END" : " outside BEGIN ... END (before BEGIN)"));
  }
  void not_after_end(const Token& command) const {
    if (phase_ == Phase::Ended) fail(command, std::string(describe(command.type)) + " after END");
  }

  // SET (sign 0), ADD (+1), SUB (-1).
  void set_or_arith(const Token& first, TokenType command, int sign) {
    const Token& t = next();
    if (t.type == TokenType::EndLine)
      fail(t, std::string("missing operands (expected ") + usage(command) + ")");
    if (!is_variable(t.type)) {
      fail(t, std::string(describe(command)) + " expects a variable first, found " + quoted(t) +
                  " (expected " + usage(command) + ")");
    }
    Variable& v = lookup(t, sign != 0);
    const std::string name = var_name(t);
    const Token& operand = peek();
    if (operand.type == TokenType::EndLine) {
      fail(operand, std::string("missing operand: ") + describe(command) + " " + name + " needs " +
                        kind_phrase(v.kind) + " value (expected " + usage(command) + ")");
    }
    const std::string needs = name + " is " + kind_phrase(v.kind);
    switch (v.kind) {
      case TokenType::B:
      case TokenType::I: {
        next();
        const long long value = integral(operand, v);
        expect_end(command);
        not_after_end(first);
        store_scalar(operand, v, name, sign == 0 ? value : v.scalar + sign * value);
        return;
      }
      case TokenType::P: {
        Eigen::Vector3d point;
        double yaw = 0;
        if (operand.type == TokenType::P) {
          next();
          const Variable& src = lookup(operand, true);
          point = src.point, yaw = src.yaw;
          if (sign != 0) point = v.point + sign * point, yaw = v.yaw + sign * yaw;
        } else if (operand.type == TokenType::X || operand.type == TokenType::Y ||
                   operand.type == TokenType::Z || operand.type == TokenType::Yaw) {
          if (sign == 0) {
            std::tie(point, yaw) = position(command);
          } else {
            const Coordinates c = coordinates(command);
            point =
                v.point + sign * Eigen::Vector3d(c.x.value_or(0), c.y.value_or(0), c.z.value_or(0));
            yaw = v.yaw + sign * c.yaw.value_or(0);
          }
        } else {
          mismatch(operand, needs + " (a P variable or X Y Z)");
        }
        expect_end(command);
        not_after_end(first);
        if ((point.array().abs() > limits_.max_coordinate).any()) {
          fail(operand, name + " would leave the workspace bounds (at most " +
                            std::to_string(static_cast<int>(limits_.max_coordinate)) + " m)");
        }
        v.point = point, v.yaw = yaw, v.set = true;
        return;
      }
      case TokenType::J: {
        std::vector<double> q = joint_values(command);
        expect_end(command);
        not_after_end(first);
        if (sign != 0) {
          for (std::size_t i = 0; i < q.size(); ++i) q[i] = v.joints[i] + sign * q[i];
        }
        v.joints = std::move(q), v.set = true;
        return;
      }
      default:
        return;
    }
  }

  void finish() {
    const bool any = init_line_ > 0 || !vars_.empty();
    switch (phase_) {
      case Phase::BeforeInit:
        report(std::max(last_line_, 1), 1,
               any ? "missing INIT, BEGIN ... END: the program has no body"
                   : "the program is empty (expected INIT, then BEGIN ... END)");
        break;
      case Phase::Initialised:
        report(last_line_, last_column_, "missing BEGIN ... END: the program has no body");
        break;
      case Phase::Body:
        report(
            last_line_, last_column_,
            "missing END: the BEGIN at line " + std::to_string(begin_line_) + " is never closed");
        break;
      case Phase::Ended:
        break;
    }
  }

  std::string file_;
  ParseLimits limits_;
  std::vector<Diagnostic> diagnostics_;
  std::vector<Instruction> instructions_;
  std::map<std::pair<TokenType, long>, Variable> vars_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int line_ = 0, last_line_ = 0, last_column_ = 1;
  int init_line_ = 0, begin_line_ = 0;
  Phase phase_ = Phase::BeforeInit;
  bool stopped_ = false;
};

}  // namespace

ParsedProgram parse_program(std::string_view source, const std::string& file,
                            const ParseLimits& limits) {
  return Parser(file, limits).run(source);
}

}  // namespace sortcell::robot_language
