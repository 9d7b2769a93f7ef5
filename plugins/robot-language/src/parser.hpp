// The analytical function of the robot language: one line at a time, a switch
// over its first word; variable commands are evaluated here, so what reaches
// the compiler is a flat list of executable instructions with literal values.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sortcell/result.hpp"

namespace sortcell::robot_language {

struct Instruction {
  enum class Kind { Init, Begin, End, Pause, Timer, Hand, MoveP, MoveL, MoveJ };
  Kind kind = Kind::Init;
  int line = 0;
  int column = 1;    // of the target operand (for reachability errors)
  std::string text;  // the statement as written, for notes
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // MoveP, MoveL: tool point (m)
  double yaw = 0.0;                                 // MoveP, MoveL: tool rotation about z (rad)
  std::vector<double> joints;                       // MoveJ (rad)
  double seconds = 0.0;                             // Timer
  bool close = false;                               // Hand: ON closes the gripper
  std::optional<double> speed;  // V: m/s (MOVEL), percent of joint speed (MOVEP, MOVEJ)
};

struct ParseLimits {
  std::size_t joint_count = 6;  // values of a J variable
  std::size_t max_line_length = 4096;
  std::size_t max_statements = 100000;  // executable statements
  std::size_t max_diagnostics = 100;
  double max_coordinate = 100.0;  // m, a sanity bound on positions
  double max_timer = 3600.0;      // s
};

struct ParsedProgram {
  std::vector<Instruction> instructions;
  std::vector<Diagnostic> diagnostics;  // empty = accepted
  int line_count = 0;
};

ParsedProgram parse_program(std::string_view source, const std::string& file,
                            const ParseLimits& limits = {});

}  // namespace sortcell::robot_language
