#include "icp.hpp"

#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Geometry>
#include <cmath>

namespace sortcell::global {

struct ModelAligner::Impl {
  Cloud::ConstPtr model;
  pcl::KdTreeFLANN<pcl::PointXYZRGBA> tree;
};

ModelAligner::ModelAligner(Cloud::ConstPtr model) : impl_(std::make_unique<Impl>()) {
  impl_->model = std::move(model);
  impl_->tree.setInputCloud(impl_->model);
}
ModelAligner::~ModelAligner() = default;
ModelAligner::ModelAligner(ModelAligner&&) noexcept = default;
ModelAligner& ModelAligner::operator=(ModelAligner&&) noexcept = default;

IcpResult ModelAligner::align(const Cloud& source, const IcpOptions& options) const {
  IcpResult result;
  if (source.empty() || impl_->model->empty()) return result;
  std::vector<Eigen::Vector3d> src;
  for (const auto& p : source)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      src.push_back(p.getVector3fMap().cast<double>());
  if (src.size() < 3) return result;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  pcl::Indices nn(1);
  std::vector<float> d2(1);
  for (int it = 0; it < options.iterations; ++it) {
    // Coarse to fine: the first third of the iterations reach 3x farther, the
    // second 1.5x, so an initial guess a centimetre or two off still converges.
    const double reach = it < options.iterations / 3       ? 3.0
                         : it < 2 * options.iterations / 3 ? 1.5
                                                           : 1.0;
    const double max2 = reach * reach * options.max_distance * options.max_distance;
    Eigen::Matrix3Xd a(3, src.size()), b(3, src.size());
    int n = 0;
    double sum2 = 0, sum = 0;
    for (const auto& s : src) {
      const Eigen::Vector3d q = T * s;
      pcl::PointXYZRGBA query;
      query.getVector3fMap() = q.cast<float>();
      if (impl_->tree.nearestKSearch(query, 1, nn, d2) < 1 || d2[0] > max2) continue;
      a.col(n) = q;
      b.col(n) = (*impl_->model)[nn[0]].getVector3fMap().cast<double>();
      sum2 += d2[0];
      sum += std::sqrt(d2[0]);
      ++n;
    }
    result.inlier_fraction = static_cast<double>(n) / src.size();
    result.rms = n ? std::sqrt(sum2 / n) : 0.0;
    result.cost = (sum + std::sqrt(max2) * static_cast<double>(src.size() - n)) / src.size();
    if (n < 3) break;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (options.rotate) {
      step.matrix() = Eigen::umeyama(a.leftCols(n), b.leftCols(n), false);
    } else {
      step.translation() = (b.leftCols(n) - a.leftCols(n)).rowwise().mean();
    }
    if (!step.matrix().allFinite()) break;  // degenerate correspondences: keep the last pose
    T = step * T;
    if (reach == 1.0 && step.translation().norm() < 1e-5 &&
        Eigen::AngleAxisd(step.rotation()).angle() < 1e-4)
      break;
  }
  result.transform = T;
  return result;
}

}  // namespace sortcell::global
