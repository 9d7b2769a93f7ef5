#include "sortcell/perception/point_index.hpp"

#include <cmath>
#include <flann/flann.hpp>
#include <limits>

namespace sortcell::perception {

struct PointIndex::Impl {
  std::vector<float> xyz;        // the finite points, packed for FLANN
  std::vector<int> cloud_index;  // xyz's k-th point is the cloud's cloud_index[k]
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> tree;
};

PointIndex::PointIndex() : impl_(std::make_unique<Impl>()) {}
PointIndex::PointIndex(const Cloud& cloud) : PointIndex() { build(cloud); }
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

void PointIndex::build(const Cloud& cloud) {
  Impl& m = *impl_;
  m.xyz.clear(), m.cloud_index.clear(), m.tree.reset();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    m.xyz.insert(m.xyz.end(), {p.x, p.y, p.z});
    m.cloud_index.push_back(static_cast<int>(i));
  }
  if (m.cloud_index.empty()) return;
  flann::Matrix<float> data(m.xyz.data(), m.cloud_index.size(), 3);
  m.tree = std::make_unique<flann::Index<flann::L2_Simple<float>>>(
      data, flann::KDTreeSingleIndexParams(10));
  m.tree->buildIndex();
}

bool PointIndex::empty() const { return !impl_->tree; }

void PointIndex::nearest(std::vector<float>& queries, std::vector<int>& index,
                         std::vector<float>& d2) const {
  const std::size_t n = queries.size() / 3;
  index.assign(n, -1);
  d2.assign(n, std::numeric_limits<float>::max());
  if (!impl_->tree || n == 0) return;
  flann::Matrix<float> q(queries.data(), n, 3);
  flann::Matrix<int> i(index.data(), n, 1);
  flann::Matrix<float> d(d2.data(), n, 1);
  flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false);
  params.cores = 1;
  impl_->tree->knnSearch(q, i, d, 1, params);
  for (int& k : index)
    if (k >= 0) k = impl_->cloud_index[static_cast<std::size_t>(k)];
}

}  // namespace sortcell::perception
