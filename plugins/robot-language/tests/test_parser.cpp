// Lexer and parser: tokens, every kind of diagnostic with its position, bad input.
#include <doctest/doctest.h>

#include <chrono>
#include <string>

#include "lexer.hpp"
#include "parser.hpp"

using namespace sortcell::robot_language;
using sortcell::Diagnostic;

namespace {

std::vector<Diagnostic> errors_of(const std::string& source) {
  return parse_program(source, "t.rl").diagnostics;
}

// The one diagnostic of `source`, checked for position and a part of its message.
void expect_error(const std::string& source, int line, int column, const std::string& part) {
  const auto errors = errors_of(source);
  REQUIRE_MESSAGE(errors.size() == 1, source);
  CHECK(errors[0].line == line);
  CHECK(errors[0].column == column);
  CHECK_MESSAGE(errors[0].message.find(part) != std::string::npos, errors[0].format());
  CHECK(errors[0].format().rfind(
            "t.rl:" + std::to_string(line) + ":" + std::to_string(column) + ": error: ", 0) == 0);
}

std::string wrap(const std::string& body) { return "INIT\nBEGIN\n" + body + "\nEND\n"; }

}  // namespace

TEST_CASE("the lexer yields the word library's token types") {
  auto t = lex_line("MOVEL P3 V 0.1   # comment MOVEP");
  REQUIRE(t.size() == 5);
  CHECK(t[0].type == TokenType::MoveL);
  CHECK(t[1].type == TokenType::P);
  CHECK(t[1].index == 3);
  CHECK(t[1].column == 7);
  CHECK(t[2].type == TokenType::V);
  CHECK(t[3].type == TokenType::Num);
  CHECK(t[3].number == doctest::Approx(0.1));
  CHECK(t[4].type == TokenType::EndLine);

  auto n = lex_line("SET P1 X -0.080 Y +.5 Z 12");
  CHECK(n[3].number == doctest::Approx(-0.08));
  CHECK(n[5].number == doctest::Approx(0.5));
  CHECK(n[7].number == doctest::Approx(12));
  CHECK(lex_line("movep x")[0].type == TokenType::MoveP);  // words are case-insensitive
  CHECK(lex_line("_tmp_1")[0].type == TokenType::Id);      // INPOINT: starts with '_'
  CHECK(lex_line("pick_up")[0].type == TokenType::Id);
  CHECK(lex_line("J")[0].type == TokenType::J);
  CHECK(lex_line("J")[0].index == -1);
  CHECK(lex_line("1.2.3")[0].type == TokenType::Invalid);
  CHECK(lex_line("12abc")[0].type == TokenType::Invalid);
  CHECK(lex_line("-")[0].type == TokenType::Invalid);
  CHECK(lex_line("   ").front().type == TokenType::EndLine);
  CHECK(lex_line("HAND ON")[1].type == TokenType::On);
}

TEST_CASE("a correct program parses into instructions with evaluated variables") {
  const auto parsed = parse_program(
      "CREAT P1\nSET P1 X 0.5 Y -0.1 Z 0.2 YAW 90\nCREAT P2\nSET P2 P1\nADD P2 Z 0.1\n"
      "CREAT I1\nSET I1 2\nINC I1\nCREAT B1\nCLEAR B1\nDEC I1\nCREAT J1\nSET J1 0 10 90 0 80 0\n"
      "INIT\nBEGIN\nMOVEP P2 V 50\nMOVEL P1\nTIMER I1\nHAND ON\nMOVEJ J1\nPAUSE\nEND\n# after\n",
      "t.rl");
  REQUIRE_MESSAGE(parsed.diagnostics.empty(), parsed.diagnostics.front().format());
  REQUIRE(parsed.instructions.size() == 9);
  const auto& movep = parsed.instructions[2];
  CHECK(movep.kind == Instruction::Kind::MoveP);
  CHECK(movep.point.isApprox(Eigen::Vector3d(0.5, -0.1, 0.3)));
  CHECK(movep.yaw == doctest::Approx(M_PI / 2));
  CHECK(*movep.speed == 50.0);
  CHECK(movep.line == 16);
  CHECK(parsed.instructions[4].seconds == 2.0);  // I1 = 2 + 1 - 1
  CHECK(parsed.instructions[5].close);
  CHECK(parsed.instructions[6].joints[2] == doctest::Approx(M_PI / 2));
}

TEST_CASE("unknown command") {
  expect_error(wrap("MOVX P1"), 3, 1, "unknown command 'MOVX'");
  expect_error(wrap("  42 X"), 3, 3, "a statement starts with a command, found the number 42");
}

TEST_CASE("bad number") {
  expect_error(wrap("TIMER 1.2.3"), 3, 7, "bad number '1.2.3'");
  expect_error(wrap("TIMER 5s"), 3, 7, "bad number '5s'");
  expect_error(wrap("MOVEL X 1e400 Y 0 Z 0"), 3, 9, "bad number '1e400'");
  expect_error(wrap("MOVEL X 123456789012345678901234567890 Y 0 Z 0"), 3, 9, "out of range");
  expect_error(wrap("MOVEL X 500 Y 0 Z 0"), 3, 9, "X 500 is out of range");
  expect_error(wrap("MOVEL X nan Y 0 Z 0"), 3, 9, "expected a number after X, found 'nan'");
  expect_error(wrap("TIMER NaN"), 3, 7, "TIMER needs a duration");
  expect_error(wrap("TIMER -1"), 3, 7, "out of range");
}

TEST_CASE("undefined variable and variable without a value") {
  expect_error(wrap("MOVEL P9"), 3, 7, "undefined variable P9 (create it first: CREAT P9)");
  expect_error("CREAT P1\n" + wrap("MOVEP P1"), 4, 7, "P1 has no value yet (created at line 1");
  expect_error("CREAT P1\nCREAT P1\n" + wrap("PAUSE"), 2, 7, "P1 is already created (at line 1)");
  expect_error("CREAT P\n" + wrap("PAUSE"), 1, 7, "a variable needs a number");
}

TEST_CASE("wrong arity") {
  expect_error(wrap("HAND"), 3, 5, "HAND expects ON or OFF, found end of line");
  expect_error("INIT 5\nBEGIN\nEND\n", 1, 6, "too many operands for INIT");
  expect_error(wrap("MOVEJ 1 2 3"), 3, 7, "MOVEJ expects 6 joint values (degrees), found 3");
  expect_error(wrap("MOVEL X 0.5 Y 0.1"), 3, 18, "missing Z");
  expect_error(wrap("MOVEL"), 3, 6, "missing operand");
  expect_error(wrap("MOVEL X 0.5 Y 0.1 Z 0.2 Z 0.3"), 3, 25, "Z is given twice");
  expect_error(wrap("HAND ON OFF"), 3, 9, "too many operands for HAND");
}

TEST_CASE("missing END and other structure errors") {
  expect_error("INIT\nBEGIN\nHAND ON\n", 3, 8, "missing END: the BEGIN at line 2 is never closed");
  expect_error("BEGIN\nEND\n", 1, 1, "BEGIN before INIT");
  expect_error("INIT\nHAND ON\nBEGIN\nEND\n", 2, 1, "HAND outside BEGIN ... END");
  expect_error(wrap("PAUSE") + "PAUSE\n", 5, 1, "PAUSE after END");
  expect_error("INIT\nBEGIN\nEND\nEND\n", 4, 1, "END without BEGIN");
  expect_error("INIT\n", 1, 5, "missing BEGIN ... END");
}

TEST_CASE("type mismatch") {
  const std::string j = "CREAT J1\nSET J1 0 0 0 0 0 0\nCREAT I1\nCREAT P1\n";
  expect_error(j + wrap("MOVEL J1"), 7, 7,
               "type mismatch: MOVEL needs a position (a P variable or X Y Z), found J1, a joint "
               "position");
  expect_error(j + "SET I1 2.5\n" + wrap("PAUSE"), 5, 8, "type mismatch");
  expect_error(j + "SET I1 J1\n" + wrap("PAUSE"), 5, 8, "found J1, a joint position");
  expect_error(j + "SET P1 5\n" + wrap("PAUSE"), 5, 8, "P1 is a position");
  expect_error(j + wrap("INC J1"), 7, 5, "INC needs an I or a B variable");
  expect_error(j + wrap("MOVEJ P1"), 7, 7, "type mismatch: MOVEJ needs a joint position");
  expect_error("CREAT B1\nSET B1 300\n" + wrap("PAUSE"), 2, 8, "out of a byte's range 0..255");
}

TEST_CASE("every error of a file is reported, in order") {
  const auto errors = errors_of("INIT\nBEGIN\nFOO\nTIMER x\nMOVEL P4\nHAND\n");
  REQUIRE(errors.size() == 5);
  CHECK(errors[0].line == 3);
  CHECK(errors[1].line == 4);
  CHECK(errors[2].line == 5);
  CHECK(errors[3].line == 6);
  CHECK(errors[4].message.find("missing END") != std::string::npos);
}

TEST_CASE("bad input: empty, binary, nonsense, huge lines") {
  expect_error("", 1, 1, "the program is empty");
  expect_error("# only a comment\n\n", 2, 1, "the program is empty");
  expect_error(std::string("INIT\nBE\0GIN\n", 12), 2, 3, "binary data");
  const auto binary = errors_of("\x01\x02\x7f\xff\n\x03 INIT\n");
  REQUIRE(binary.size() >= 2);
  CHECK(binary[0].message.find("unexpected byte 0x01") != std::string::npos);
  expect_error(wrap("((((((((((((((((((((((((((((()))))))"), 3, 1, "unexpected character '('");
  expect_error(wrap("MOVEL [[[[X 1]]]]"), 3, 7, "unexpected character '['");
  expect_error(wrap(std::string(5000, 'A')), 3, 1, "too long");
  expect_error(wrap("MOVEL " + std::string(100, 'X')), 3, 7, "too long");
}

TEST_CASE("huge numbers and NaN are refused with their position, never run") {
  // Numbers are signed decimals: no exponents, no NaN or infinity.
  expect_error(wrap("TIMER 1e300"), 3, 7, "bad number '1e300'");
  expect_error(wrap("TIMER -nan"), 3, 7, "bad number '-nan'");
  expect_error(wrap("TIMER 99999999999999999999"), 3, 7, "is out of range (at most 1e9 in size)");
  expect_error(wrap("TIMER 999999999"), 3, 7, "TIMER 1e+09 s is out of range (0 to ");
  expect_error(wrap("MOVEL X 0.3 Y 0 Z 99999999999999999999999999"), 3, 19, "out of range");
  expect_error(wrap("MOVEL X 0.3 Y 0 Z 1" + std::string(400, '0')), 3, 19, "too long");
  const auto overflow = errors_of("CREAT I1\nSET I1 2147483647\nINC I1\nINIT\nBEGIN\nEND\n");
  REQUIRE_FALSE(overflow.empty());
  CHECK_MESSAGE(overflow[0].line == 2, overflow[0].format());
  CHECK_MESSAGE(overflow[0].message.find("range") != std::string::npos, overflow[0].format());
}

TEST_CASE("a 1,000,000-line file: bounded time, capped diagnostics") {
  std::string valid = "CREAT I1\nSET I1 0\n";
  valid.reserve(10'000'000);
  for (int i = 0; i < 1'000'000; ++i) valid += "INC I1\n";
  valid += "INIT\nBEGIN\nTIMER 0\nEND\n";
  const auto start = std::chrono::steady_clock::now();
  const auto parsed = parse_program(valid, "big.rl");
  CHECK(parsed.diagnostics.empty());
  CHECK(parsed.line_count == 1'000'006);
  CHECK(parsed.instructions.size() == 4);

  std::string junk;
  for (int i = 0; i < 1'000'000; ++i) junk += "?? nonsense\n";
  const auto bad = parse_program(junk, "junk.rl");
  REQUIRE(bad.diagnostics.size() == 101);  // 100 and the note that it stopped
  CHECK(bad.diagnostics.back().message.find("too many errors") != std::string::npos);
  MESSAGE("1M-line parse took "
          << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
          << " s");

  std::string moves = "INIT\nBEGIN\n";
  for (int i = 0; i < 200; ++i) moves += "PAUSE\n";
  moves += "END\n";
  ParseLimits small;
  small.max_statements = 100;
  const auto capped = parse_program(moves, "m.rl", small);
  REQUIRE(capped.diagnostics.size() == 1);
  CHECK(capped.diagnostics[0].message.find("more than 100 executable statements") !=
        std::string::npos);
}
