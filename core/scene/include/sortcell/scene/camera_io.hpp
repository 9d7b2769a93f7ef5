// camera.yaml: pin-hole intrinsics and the camera pose in the robot frame.
//
//   width: 640
//   height: 480
//   fx: 525.0
//   fy: 525.0
//   cx: 319.5
//   cy: 239.5
//   T_robot_camera: [16 numbers, row-major]   # or a nested 4x4 list
//
// T_robot_camera maps camera optical-frame points (x right, y down, z forward)
// into the robot frame. Its last row must be 0 0 0 1 and its rotation orthonormal.
#pragma once

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::scene {

// Errors read `FILE:LINE:COL: error: message`.
Result<Camera> read_camera_yaml(const std::filesystem::path& path);

// A camera given inline (a cell config's `camera:` section); `file` names the
// document for diagnostics. Every key is required.
Result<Camera> parse_camera(const YAML::Node& node, const std::string& file);

std::string format_camera_yaml(const Camera& camera);
// Written atomically (temporary file + rename).
Status write_camera_yaml(const std::filesystem::path& path, const Camera& camera);

}  // namespace sortcell::scene
