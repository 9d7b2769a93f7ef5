// The features of one model: its voxelled cloud, normals, keypoints, descriptors
// and the search structures built on them. Computed once, cached on disk.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "features.hpp"
#include "sortcell/perception/point_index.hpp"

namespace sortcell::localfeatures {

using perception::PointIndex;

struct ModelFeatures {
  Cloud::Ptr cloud;              // voxelled, model frame
  detail::Normals::Ptr normals;  // outward
  pcl::Indices keypoints;        // into cloud, aligned with the descriptor rows
  detail::Descriptors descriptors;
  bool coloured = false;  // the model carries colour (not all black)

  // Built after computing or loading.
  PointIndex points;  // over cloud
};

namespace detail {

// A key that changes whenever the model's points or a feature option change.
std::string cache_key(const Model& model, const Options& options);
std::optional<ModelFeatures> read_cache(const std::filesystem::path& file);
Status write_cache(const std::filesystem::path& file, const ModelFeatures& features);

}  // namespace detail
}  // namespace sortcell::localfeatures
