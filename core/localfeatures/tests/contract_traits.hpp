// Traits of the generic and the Recogniser contract for the cshot and fpfh
// plugins: a library of two procedural models written to a temporary folder.
// The including test defines SORTCELL_TEST_PLUGIN and LOCALFEATURES_PLUGIN_NAME.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/scene/model_library.hpp"

namespace localfeatures_contract {

// An ellipsoid with semi-axes a, b, c, bottom at z = 0; colour varies with height
// (a fruit is not one flat colour, and colour SHOT needs some texture).
inline sortcell::Cloud::Ptr ellipsoid(double a, double b, double c, std::uint8_t r,
                                      std::uint8_t g, std::uint8_t bl) {
  auto cloud = std::make_shared<sortcell::Cloud>();
  const int n = 6000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rr = std::sqrt(1 - z * z);
    pcl::PointXYZRGBA p;
    p.x = static_cast<float>(a * rr * std::cos(golden * i));
    p.y = static_cast<float>(b * rr * std::sin(golden * i));
    p.z = static_cast<float>(c * z + c);
    const double shade = 0.75 + 0.25 * z;
    p.r = static_cast<std::uint8_t>(r * shade), p.g = static_cast<std::uint8_t>(g * shade);
    p.b = static_cast<std::uint8_t>(bl * shade), p.a = 255;
    cloud->push_back(p);
  }
  return cloud;
}

inline sortcell::Cloud::Ptr apple() { return ellipsoid(0.04, 0.04, 0.036, 200, 30, 30); }

inline std::filesystem::path library_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("sortcell-" LOCALFEATURES_PLUGIN_NAME "-contract-" + std::to_string(::getpid()));
    auto write = [&](const std::string& id, const std::string& name, const std::string& colour,
                     sortcell::Cloud::Ptr cloud, bool symmetric) {
      sortcell::scene::ObjectModel m;
      m.id = id, m.category = "fruit", m.name = name, m.colour = colour, m.shape = "sphere";
      m.symmetric = symmetric;
      m.cloud = cloud;
      const auto [extents, centre] = sortcell::scene::bounding_box(*cloud);
      m.extents = extents, m.box_centre = centre;
      REQUIRE(sortcell::scene::write_model(m, d / id).ok());
    };
    write("red_ball", "apple", "red", apple(), true);
    write("green_rod", "banana", "green", ellipsoid(0.09, 0.02, 0.02, 60, 180, 40), false);
    return d;
  }();
  return dir;
}

struct Traits {
  using Interface = sortcell::Recogniser;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string recognition_params() {
    return "{models: '" + library_dir().string() + "', ransac_iterations: 500}";
  }
  static std::string valid_params() { return recognition_params(); }
  static std::vector<std::string> invalid_params() {
    const std::string lib = "models: '" + library_dir().string() + "'";
    return {"{}",  // models is required
            "{models: '/no/such/folder'}",
            "{" + lib + ", keypoints: harris}",
            "{" + lib + ", voxel: -1}",
            "{" + lib + ", min_scale: 0.9, max_scale: 1.0, estimate_scale: true, unknown_key: 1}",
            "{" + lib + ", model_ids: [no_such_model]}"};
  }
  static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment&) {
    auto frame = sortcell::conformance::make_frame(
        sortcell::conformance::render_frame(nullptr, {}, true), "table");
    return r.recognise(frame).ok();
  }
  static sortcell::Cloud::Ptr model_cloud() { return apple(); }
  static std::string model_name() { return "apple"; }
  static double position_tolerance() { return 0.005; }
};

}  // namespace localfeatures_contract
