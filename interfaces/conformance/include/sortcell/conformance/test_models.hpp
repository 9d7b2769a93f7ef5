// Procedural object models for recogniser tests, and a library of two of them
// written to a temporary folder: a red apple-sized ball and a green banana-like
// rod. Writing the library needs sortcell::scene: link it beside conformance.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/scene/model_library.hpp"
#include "sortcell/types.hpp"

namespace sortcell::conformance {

// An ellipsoid with semi-axes a, b, c and its bottom at z = 0, evenly sampled.
// The colour darkens toward the bottom: a fruit is not one flat colour, and
// colour descriptors need some texture; the hue stays the same.
inline Cloud::Ptr ellipsoid(double a, double b, double c, std::uint8_t r, std::uint8_t g,
                            std::uint8_t bl) {
  auto cloud = std::make_shared<Cloud>();
  const int n = 6000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, ring = std::sqrt(1 - z * z);
    const double shade = 0.75 + 0.25 * z;
    pcl::PointXYZRGBA p;
    p.x = static_cast<float>(a * ring * std::cos(golden * i));
    p.y = static_cast<float>(b * ring * std::sin(golden * i));
    p.z = static_cast<float>(c * z + c);
    p.r = static_cast<std::uint8_t>(r * shade);
    p.g = static_cast<std::uint8_t>(g * shade);
    p.b = static_cast<std::uint8_t>(bl * shade);
    p.a = 255;
    cloud->push_back(p);
  }
  return cloud;
}

inline Cloud::Ptr test_apple() { return ellipsoid(0.04, 0.04, 0.036, 200, 30, 30); }
inline Cloud::Ptr test_banana() { return ellipsoid(0.09, 0.02, 0.02, 60, 180, 40); }

// The folder of a library holding `red_ball` (apple, symmetric) and `green_rod`
// (banana, not symmetric); written once per process, removed at its exit.
inline const std::filesystem::path& test_model_library() {
  static const TempDir dir("sortcell-test-models");
  static const bool written = [] {
    auto write = [](const std::string& id, const std::string& name, const std::string& colour,
                    Cloud::Ptr cloud, bool symmetric) {
      scene::ObjectModel m;
      m.id = id, m.category = "fruit", m.name = name, m.colour = colour, m.shape = "sphere";
      m.symmetric = symmetric;
      m.cloud = cloud;
      const auto [extents, centre] = scene::bounding_box(*cloud);
      m.extents = extents, m.box_centre = centre;
      REQUIRE(scene::write_model(m, dir.path / id).ok());
    };
    write("red_ball", "apple", "red", test_apple(), true);
    write("green_rod", "banana", "green", test_banana(), false);
    return true;
  }();
  (void)written;
  return dir.path;
}

}  // namespace sortcell::conformance
