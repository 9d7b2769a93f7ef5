#include <doctest/doctest.h>

#include <cmath>

#include "sortcell/perception/views.hpp"

using namespace sortcell::perception;

namespace {
// A dense sphere of radius 5 cm around the origin.
sortcell::Cloud sphere() {
  sortcell::Cloud c;
  const int n = 6000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    pcl::PointXYZRGBA p;
    p.x = static_cast<float>(0.05 * r * std::cos(golden * i));
    p.y = static_cast<float>(0.05 * r * std::sin(golden * i));
    p.z = static_cast<float>(0.05 * z);
    c.push_back(p);
  }
  return c;
}
}  // namespace

TEST_CASE("view poses look at the centre from the requested distance") {
  const auto poses = view_poses(Eigen::Vector3d(0, 0, 0.1), 20, 1.0, 0.0);
  REQUIRE(poses.size() == 20);
  for (const auto& T : poses) {
    const Eigen::Vector3d to_centre = Eigen::Vector3d(0, 0, 0.1) - T.translation();
    CHECK(to_centre.norm() == doctest::Approx(1.0));
    CHECK(T.linear().col(2).dot(to_centre.normalized()) == doctest::Approx(1.0));
    CHECK(T.translation().z() >= 0.1 - 1e-9);  // elevation >= 0
    CHECK(std::abs(T.linear().determinant() - 1.0) < 1e-9);
  }
}

TEST_CASE("a rendered view holds only the side facing the camera") {
  const auto model = sphere();
  const auto poses = view_poses(Eigen::Vector3d::Zero(), 1, 1.0);  // from +z
  const auto view = render_view(model, poses[0]);
  REQUIRE(view->size() > 100);
  CHECK(view->size() < model.size() / 2);
  for (const auto& p : *view) CHECK(p.z > -0.01f);
}
