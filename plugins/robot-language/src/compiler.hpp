// The compiling function: executable instructions -> rows of an execution
// matrix, each led by its check code. Motion goes through the arm's
// kinematics and is sampled in time on trapezoidal speed profiles.
#pragma once

#include <string>
#include <vector>

#include "parser.hpp"
#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::robot_language {

struct CompileOptions {
  double row_time = 0.1;              // s between rows of a motion
  double joint_speed = 50.0;          // MOVEP, MOVEJ: percent of each joint's velocity limit
  double linear_speed = 0.2;          // MOVEL: m/s
  double linear_acceleration = 0.5;   // MOVEL: m/s^2
  double angular_speed = 1.0;         // MOVEL: rad/s of the tool about z
  double angular_acceleration = 2.0;  // MOVEL: rad/s^2
  double line_step = 0.01;            // MOVEL: at most this far (m) between rows
  double hand_time = 0.5;             // s a HAND row takes
  std::size_t max_rows = 200000;
  Eigen::Vector3d home{0.3, 0.0, 0.6};  // INIT takes the arm here, gripper down
  std::vector<double> home_seed;        // rad; IK seed for home (empty: middle of the limits)
};

// Errors hold every diagnostic, one `FILE:LINE:COL: error: ...` a line.
Result<ExecutionMatrix> compile_program(const std::vector<Instruction>& program,
                                        const Kinematics* arm, const CompileOptions& options,
                                        const std::string& file);

// Both steps; the parse diagnostics when there are any, else the compile's.
Result<ExecutionMatrix> compile_source(std::string_view source, const std::string& file,
                                       const Kinematics* arm, const CompileOptions& options);

}  // namespace sortcell::robot_language
