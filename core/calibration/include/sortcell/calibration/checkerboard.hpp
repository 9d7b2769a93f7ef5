// The paper's checkerboard calibration: find a printed chessboard in the colour image of
// an organised RGB-D cloud, take its corners' 3D points from the depth and fit the
// board's pose in the camera frame. Used for the camera extrinsic (a board at a known
// place in the robot frame) and for the view poses of object modelling (the board is the
// common frame of all views). OpenCV stays inside the library: this header needs Eigen only.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::calibration {

// A board of rows x cols squares of `square` metres, as render::make_checkerboard draws
// it. The board frame: origin at the pattern's centre, x along the columns, y along the
// rows, z out of the printed face; the square at (min x, min y) is black. The detector
// uses the (rows - 1) x (cols - 1) inner corners. With rows + cols odd the pattern has
// no half-turn symmetry, so the board frame is found without ambiguity.
struct BoardSpec {
  int rows = 7;
  int cols = 10;
  double square = 0.025;
};

// "ROWSxCOLS" (squares), e.g. "7x10"; the message names what was expected.
Result<BoardSpec> parse_board(const std::string& text, double square);

// Inner corner (r, c), r < rows - 1, c < cols - 1, in the board frame.
Eigen::Vector3d corner_position(const BoardSpec& board, int r, int c);

struct DetectOptions {
  double plane_min_inlier = 0.002;  // m: the plane's inlier band is max(this, 3 robust sigma)
  int min_plane_points = 200;       // depth returns on the board needed for the plane
};

struct BoardPose {
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> image_corners;       // sub-pixel, in board order (row-major r, c)
  std::vector<Eigen::Vector3d> camera_corners;      // corner rays meeting the board plane
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // camera frame: n . p + d = 0, n to camera
  std::size_t plane_points = 0;                     // depth returns the plane was fitted to
  double plane_rms = 0;                             // m, their distance to it
  double fit_rms = 0;                // m, corners vs the board geometry after the rigid fit
  bool half_turn_ambiguous = false;  // rows + cols even: the pose is known up to a half turn
};

// Finds the board in an organised cloud (camera optical frame) taken with `intrinsics`.
// Errors say what failed: no organised cloud, no board found, too few depth returns.
Result<BoardPose> find_board(const Cloud& cloud, const CameraIntrinsics& intrinsics,
                             const BoardSpec& board, const DetectOptions& options = {});

// The camera extrinsic from a board at a known pose in the robot frame.
Eigen::Isometry3d camera_extrinsic(const Eigen::Isometry3d& T_robot_board, const BoardPose& pose);

// The rigid transform T minimising sum |T from_i - to_i|^2 (Umeyama / SVD, no scale).
// Needs at least three points that are not all on one line.
Eigen::Isometry3d fit_rigid(const std::vector<Eigen::Vector3d>& from,
                            const std::vector<Eigen::Vector3d>& to);

// The mean of nearby poses (frames of one static board): mean translation, normalised mean
// quaternion. Averaging frames shrinks the depth noise's share of the error.
Eigen::Isometry3d average_pose(const std::vector<Eigen::Isometry3d>& poses);

// Rotation angle (degrees) and translation distance (m) between two poses.
double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace sortcell::calibration
