// The features of one model: its voxelled cloud, normals, keypoints, descriptors
// and the search structures built on them. Computed once, cached on disk.
#pragma once

#include <filesystem>
#include <flann/flann.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "features.hpp"

namespace sortcell::localfeatures {

// Exact nearest neighbours of many points in one call. pcl::KdTreeFLANN enters an
// OpenMP region for every single query, which was most of the ICP's time.
class PointIndex {
 public:
  void build(const Cloud& cloud) {
    xyz_.clear();
    for (const auto& p : cloud) xyz_.insert(xyz_.end(), {p.x, p.y, p.z});
    if (xyz_.empty()) return;
    flann::Matrix<float> data(xyz_.data(), xyz_.size() / 3, 3);
    index_ = std::make_unique<flann::Index<flann::L2_Simple<float>>>(
        data, flann::KDTreeSingleIndexParams(15));
    index_->buildIndex();
  }
  // For each query point (x, y, z, x, y, z, ...; all finite) the index of the nearest
  // point and the squared distance to it.
  void nearest(std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2) const {
    const std::size_t n = queries.size() / 3;
    index.assign(n, -1);
    d2.assign(n, std::numeric_limits<float>::max());
    if (!index_ || n == 0) return;
    flann::Matrix<float> q(queries.data(), n, 3);
    flann::Matrix<int> i(index.data(), n, 1);
    flann::Matrix<float> d(d2.data(), n, 1);
    flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED);
    params.cores = 1;
    index_->knnSearch(q, i, d, 1, params);
  }

 private:
  std::vector<float> xyz_;
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> index_;
};

struct ModelFeatures {
  Cloud::Ptr cloud;              // voxelled, model frame
  detail::Normals::Ptr normals;  // outward
  pcl::Indices keypoints;        // into cloud, aligned with the descriptor rows
  detail::Descriptors descriptors;
  bool coloured = false;  // the model carries colour (not all black)

  // Built after computing or loading.
  std::unique_ptr<flann::Index<flann::L2<float>>> index;
  PointIndex points;  // over cloud
};

namespace detail {

// A key that changes whenever the model's points or a feature option change.
std::string cache_key(const Model& model, const Options& options);
std::optional<ModelFeatures> read_cache(const std::filesystem::path& file);
Status write_cache(const std::filesystem::path& file, const ModelFeatures& features);

}  // namespace detail
}  // namespace sortcell::localfeatures
