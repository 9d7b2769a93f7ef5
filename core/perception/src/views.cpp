#include "sortcell/perception/views.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sortcell::perception {

std::vector<Eigen::Isometry3d> view_poses(const Eigen::Vector3d& centre, int count, double distance,
                                          double min_elevation_deg) {
  std::vector<Eigen::Isometry3d> poses;
  const double min_z = std::sin(std::clamp(min_elevation_deg, -90.0, 90.0) * M_PI / 180.0);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    // Heights evenly spaced in [min_z, 1]: equal-area bands of the allowed cap.
    const double z = count == 1 ? 1.0 : 1.0 - (1.0 - min_z) * i / (count - 1.0);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Eigen::Vector3d forward = -d;  // the optical axis looks at the centre
    Eigen::Vector3d up =
        std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d x = forward.cross(up).normalized();  // image right
    const Eigen::Vector3d y = forward.cross(x).normalized();   // image down
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << x, y, forward;
    T.translation() = centre + distance * d;
    poses.push_back(T);
  }
  return poses;
}

Cloud::Ptr render_view(const Cloud& model, const Eigen::Isometry3d& T_model_camera,
                       const ViewOptions& o) {
  const int n = o.image_size;
  const double c = 0.5 * (n - 1);
  const Eigen::Isometry3d T_camera_model = T_model_camera.inverse();
  std::vector<float> depth(static_cast<std::size_t>(n * n), std::numeric_limits<float>::infinity());
  std::vector<int> owner(static_cast<std::size_t>(n * n), -1);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const auto& p = model[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = T_camera_model * Eigen::Vector3d(p.x, p.y, p.z);
    if (q.z() <= 1e-6) continue;
    const int u = static_cast<int>(std::lround(o.focal * q.x() / q.z() + c));
    const int v = static_cast<int>(std::lround(o.focal * q.y() / q.z() + c));
    if (u < 0 || v < 0 || u >= n || v >= n) continue;
    const int k = v * n + u;
    if (q.z() < depth[k]) {
      depth[k] = static_cast<float>(q.z());
      owner[k] = static_cast<int>(i);
    }
  }
  // A pixel whose nearest point lies behind the surface seen in its 3x3
  // neighbourhood shows the far side through a gap between model points: drop it.
  auto out = std::make_shared<Cloud>();
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const int k = v * n + u;
      if (owner[k] < 0) continue;
      float front = depth[k];
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= n || vv >= n) continue;
          front = std::min(front, depth[vv * n + uu]);
        }
      if (depth[k] > front + o.depth_tolerance) continue;
      out->push_back(model[owner[k]]);
    }
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  return out;
}

}  // namespace sortcell::perception
