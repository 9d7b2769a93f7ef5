// Point cloud files as the project reads them (scene::load_cloud, used by the
// pcd scene source and `sortcell recognise`): the bytes become a file, are
// loaded, and the cloud is moved into the robot frame as a frame would be.
#pragma once

#include <cmath>
#include <cstdint>

#include "fuzz_support.hpp"
#include "sortcell/scene/cloud_io.hpp"

namespace sortcell::fuzz {

inline int fuzz_one_pcd(const std::uint8_t* data, std::size_t size) {
  const auto path = write_input(data, size, "scene.pcd");
  auto cloud = scene::load_cloud(path);
  if (!cloud) {
    require(cloud.message().rfind(path.string(), 0) == 0, "an error names the file",
            cloud.message());
    return 0;
  }
  const Cloud& c = **cloud;
  require(c.size() == static_cast<std::size_t>(c.width) * c.height, "width x height points");
  require(scene::count_finite(c) > 0, "an accepted cloud has a finite point");
  Camera camera;
  const auto moved = scene::to_robot_frame(c, camera);
  require(moved->size() == c.size(), "the robot-frame cloud keeps every point");
  return 0;
}

}  // namespace sortcell::fuzz
