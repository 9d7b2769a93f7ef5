// camera.yaml (read beside every scene and by `sortcell recognise --camera`).
// A camera it accepts is written back and read again unchanged.
#pragma once

#include <cstdint>

#include "fuzz_support.hpp"
#include "sortcell/scene/camera_io.hpp"

namespace sortcell::fuzz {

inline int fuzz_one_camera(const std::uint8_t* data, std::size_t size) {
  const auto path = write_input(data, size, "camera.yaml");
  auto camera = scene::read_camera_yaml(path);
  if (!camera) {
    require(camera.message().rfind(path.string(), 0) == 0, "an error names the file",
            camera.message());
    return 0;
  }
  const auto stored = scratch_dir() / "camera-stored.yaml";
  const Status written = scene::write_camera_yaml(stored, *camera);
  require(written.ok(), "an accepted camera can be written", written.ok() ? "" : written.message());
  auto again = scene::read_camera_yaml(stored);
  require(again.ok(), "a written camera reads back",
          again.ok() ? scene::format_camera_yaml(*camera) : again.message());
  require(again->intrinsics.width == camera->intrinsics.width &&
              again->intrinsics.height == camera->intrinsics.height,
          "the round trip keeps the image size");
  return 0;
}

}  // namespace sortcell::fuzz
