// Safe motion: before the first row of an execution matrix runs, every row is
// checked against the cell's limits (`cell.limits` of the cell config): joint
// limits, joint and tool speeds, joint accelerations, the workspace box, the
// table and the destinations. A violation refuses the whole matrix, with the
// row, its program line and the reason.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::program {

struct MotionLimits {
  std::vector<double> accelerations;  // rad/s^2 per moving joint; empty: the arm model's (2)
  double tool_speed = 1.0;            // m/s: fastest the tool point may move
  // The box the tool point stays in (robot frame); unset: see workspace_of().
  std::optional<Eigen::Vector3d> workspace_min, workspace_max;
  double table_clearance = 0.03;     // m: the tool point stays this high above the table top ...
  double grasp_radius = 0.03;        // ... except within this horizontal distance of a HAND point
  double destination_size = 0.30;    // m: side of a destination's square footprint at its slot
  double destination_height = 0.12;  // m: height of a destination's walls above its slot
};

// Reads `cell.limits` (keys as the field names; workspace: {min: [x,y,z], max: [x,y,z]}).
// Every problem as FILE:LINE:COL: error: message; a null node gives the defaults.
Result<MotionLimits> read_motion_limits(const YAML::Node& node, const std::string& file);
// The same from a whole cell config document (its cell.limits, when there is one).
Result<MotionLimits> read_cell_limits(const YAML::Node& config_root, const std::string& file);

// The configured workspace box, or the box around the table, the slots and home,
// grown by 0.3 m sideways, from the table top to 0.5 m above the highest of them.
std::pair<Eigen::Vector3d, Eigen::Vector3d> workspace_of(const CellGeometry& cell,
                                                         const MotionLimits& limits);

struct Violation {
  std::size_t row = 0;  // 0-based index into the matrix
  std::string message;  // "row 12 (line 7, MOVEL P3): the tool at (...) ..."
};

// Every reason (up to `max_violations`) why `matrix` must not run on `arm` in `cell`.
// Consecutive MOVE rows of one program line are one blended motion: the arm
// passes through them at each row's average speed, so their accelerations count.
std::vector<Violation> check_motion(const ExecutionMatrix& matrix, const Kinematics& arm,
                                    const CellGeometry& cell, const MotionLimits& limits,
                                    std::size_t max_violations = 10);

// The slot whose destination box (`destination_size` square, from the slot's z up to
// `destination_height`), grown sideways by `margin`, holds `p`, or none. Every slot
// counts, with a container or not.
const DestinationSlot* destination_containing(const CellGeometry& cell, const MotionLimits& limits,
                                              const Eigen::Vector3d& p, double margin = 0.0);

// "row 12 (line 7, MOVEL P3)": how messages name a row (0-based `index`).
std::string row_name(std::size_t index, const MatrixRow& row);

// True when row `i` continues into row `i + 1` without stopping (one MOVEL/MOVEP/MOVEJ).
bool blends_into_next(const ExecutionMatrix& matrix, std::size_t i);

}  // namespace sortcell::program
