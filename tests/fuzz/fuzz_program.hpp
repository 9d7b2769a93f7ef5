// Robot language: lexer, parser and compiler on the default arm, then the
// executor's own check of the matrix. Whatever the source, the compiler either
// reports diagnostics or yields rows the executor accepts, with every joint
// target inside the arm's limits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "compiler.hpp"
#include "fuzz_support.hpp"
#include "lexer.hpp"
#include "sortcell/kinematics/arm.hpp"
#include "sortcell/program/executor.hpp"

namespace sortcell::fuzz {

inline const Kinematics& fuzz_arm() {
  static const std::unique_ptr<Kinematics> arm = [] {
    auto loaded = kinematics::load_arm(SORTCELL_FUZZ_SOURCE_DIR "/configs/arm/sortcell_arm.urdf",
                                       "base_link", "tool0");
    require(loaded.ok(), "the default arm loads", loaded.ok() ? "" : loaded.message());
    return std::move(*loaded);
  }();
  return *arm;
}

inline int fuzz_one_program(const std::uint8_t* data, std::size_t size) {
  const std::string_view source = as_text(data, size);
  // The lexer alone, line by line: every line ends with an EndLine token.
  for (std::size_t start = 0; start <= source.size();) {
    std::size_t end = source.find('\n', start);
    if (end == std::string_view::npos) end = source.size();
    const auto tokens = robot_language::lex_line(source.substr(start, end - start));
    require(!tokens.empty() && tokens.back().type == robot_language::TokenType::EndLine,
            "lex_line ends with EndLine");
    start = end + 1;
  }
  const Kinematics& arm = fuzz_arm();
  robot_language::CompileOptions options;
  for (double deg : {0.0, 20.0, 90.0, 0.0, 70.0, 0.0})
    options.home_seed.push_back(deg * M_PI / 180);
  auto matrix = robot_language::compile_source(source, "fuzz.rl", &arm, options);
  if (!matrix) {
    require(!matrix.message().empty(), "a refused program has a diagnostic");
    return 0;
  }
  const auto limits = arm.joints();
  const Status valid = program::validate(*matrix, limits.size());
  require(valid.ok(), "compiled rows pass the executor's check", valid.ok() ? "" : valid.message());
  for (const auto& row : matrix->rows) {
    for (std::size_t j = 0; j < row.joints.size(); ++j) {
      require(row.joints[j] >= limits[j].lower - 1e-6 && row.joints[j] <= limits[j].upper + 1e-6,
              "compiled joint targets lie inside the joint limits", row.note);
    }
  }
  return 0;
}

}  // namespace sortcell::fuzz
