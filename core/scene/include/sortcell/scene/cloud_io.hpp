// Point cloud files: PCD (ascii, binary, binary_compressed) and PLY.
#pragma once

#include <cstddef>
#include <filesystem>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::scene {

// Loads any cloud with x, y, z fields (XYZ, XYZRGB, XYZRGBA, `label x y z rgba`, ...)
// as XYZRGBA. Alpha is set to 255 (files often store 0); clouds without colour
// come out black. An organised cloud stays organised (width x height, NaN kept).
// Missing, truncated, non-PCD/PLY, empty (no finite point) or x/y/z-less files
// give one error naming the file.
Result<Cloud::Ptr> load_cloud(const std::filesystem::path& path);

// Binary PCD, fields x y z rgba, organisation kept. Atomic (temporary + rename).
Status save_cloud_binary(const std::filesystem::path& path, const Cloud& cloud);

std::size_t count_finite(const Cloud& cloud);

// The cloud of a frame moved into the robot frame by its T_robot_camera
// (organisation and NaN points kept).
Cloud::Ptr to_robot_frame(const Cloud& cloud, const Camera& camera);

}  // namespace sortcell::scene
