// A small ray-cast scene for the tests: a table plane z = 0 seen from above by a
// pin-hole camera, with coloured spheres on it. Organised, camera optical frame.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "sortcell/types.hpp"

namespace fixture {

struct Sphere {
  Eigen::Vector3d centre;
  double radius;
  std::uint8_t r, g, b;
};

// Camera at `eye` (robot frame) looking straight down (optical z = -robot z).
inline Eigen::Isometry3d looking_down(const Eigen::Vector3d& eye) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, -1, 0,   // camera x (right) = robot -y
      -1, 0, 0,             // camera y (down)  = robot -x
      0, 0, -1;             // camera z (forward) = robot -z
  T.translation() = eye;
  return T;
}

inline sortcell::Cloud::Ptr render(const std::vector<Sphere>& spheres,
                                   const Eigen::Isometry3d& T_robot_camera, bool table = true,
                                   int w = 160, int h = 120, double f = 131.25) {
  auto cloud = std::make_shared<sortcell::Cloud>(w, h);
  const Eigen::Vector3d eye = T_robot_camera.translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_c((u - 0.5 * (w - 1)) / f, (v - 0.5 * (h - 1)) / f, 1.0);
      const Eigen::Vector3d dir = (T_robot_camera.linear() * ray_c).normalized();
      double best = std::numeric_limits<double>::infinity();
      std::uint8_t r = 0, g = 0, b = 0;
      for (const auto& s : spheres) {
        const Eigen::Vector3d oc = eye - s.centre;
        const double bq = oc.dot(dir), c = oc.squaredNorm() - s.radius * s.radius;
        const double disc = bq * bq - c;
        if (disc < 0) continue;
        const double t = -bq - std::sqrt(disc);
        if (t > 0 && t < best) {
          best = t;
          r = s.r, g = s.g, b = s.b;
        }
      }
      if (table && dir.z() < 0) {
        const double t = -eye.z() / dir.z();
        const Eigen::Vector3d p = eye + t * dir;
        if (t < best && std::abs(p.x() - 0.55) < 0.35 && std::abs(p.y()) < 0.5) {
          best = t;
          r = 200, g = 200, b = 190;
        }
      }
      auto& pt = cloud->at(u, v);
      if (!std::isfinite(best)) {
        pt.x = pt.y = pt.z = nan;
        continue;
      }
      const Eigen::Vector3d pc = T_robot_camera.inverse() * (eye + best * dir);
      pt.x = static_cast<float>(pc.x());
      pt.y = static_cast<float>(pc.y());
      pt.z = static_cast<float>(pc.z());
      pt.r = r, pt.g = g, pt.b = b, pt.a = 255;
    }
  cloud->is_dense = false;
  return cloud;
}

}  // namespace fixture
