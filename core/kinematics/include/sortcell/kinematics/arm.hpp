// The arm of a cell: a serial chain read from URDF (urdfdom) and solved with
// orocos-kdl. Implements the Kinematics service of sortcell/services.hpp.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/services.hpp"

namespace sortcell::kinematics {

// Loads the chain base_link -> tool_link of a URDF. Joint position and velocity
// limits come from the URDF's <limit> elements; accelerations (URDF has none)
// default to 2 rad/s^2 unless given (one per moving joint, from the cell config).
// Errors name the file and, for XML problems, what urdfdom reported.
Result<std::unique_ptr<Kinematics>> load_arm(const std::filesystem::path& urdf,
                                             const std::string& base_link = "base_link",
                                             const std::string& tool_link = "tool0");
Result<std::unique_ptr<Kinematics>> load_arm(const std::filesystem::path& urdf,
                                             const std::string& base_link,
                                             const std::string& tool_link,
                                             const std::vector<double>& accelerations);

// The tool pose "gripper pointing down" at `position`, rotated by `yaw` about z:
// tool z axis = -z of the robot frame, tool x axis = (cos yaw, sin yaw, 0).
Eigen::Isometry3d tool_down(const Eigen::Vector3d& position, double yaw = 0.0);

// Poses on the straight line from `from` to `to` (orientation slerped), spaced so
// that no step moves more than `max_step` m or turns more than `max_turn` rad.
// The first pose is after `from`; the last is exactly `to`.
std::vector<Eigen::Isometry3d> interpolate_line(const Eigen::Isometry3d& from,
                                                const Eigen::Isometry3d& to, double max_step,
                                                double max_turn = 0.05);

// Joint solutions of `poses`, each seeded with the one before (the first with
// `seed`). Fails naming the first pose that has no solution or that would need
// a joint jump larger than `max_jump` rad (a branch flip inside a straight move).
Result<std::vector<std::vector<double>>> solve_path(const Kinematics& arm,
                                                    const std::vector<Eigen::Isometry3d>& poses,
                                                    const std::vector<double>& seed,
                                                    double max_jump = 0.5);

// "(0.350, 0.100, 0.560)": how positions appear in messages.
std::string format_point(const Eigen::Vector3d& p);

}  // namespace sortcell::kinematics
