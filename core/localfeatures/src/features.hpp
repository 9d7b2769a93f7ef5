// Normals, keypoints and descriptors: the PCL-heavy part of the pipeline, kept
// in one translation unit (features.cpp) because PCL templates compile slowly.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "sortcell/localfeatures/pipeline.hpp"

namespace sortcell::localfeatures::detail {

using Normals = pcl::PointCloud<pcl::Normal>;

// Normals flipped towards `viewpoint`, or away from it when `outward` (a whole
// model seen from its centre). Points without a normal get NaN.
Normals::Ptr estimate_normals(const Cloud& cloud, double radius, const Eigen::Vector3f& viewpoint,
                              bool outward, int threads);

// Keypoints of the points of each region (indices into `cloud`); regions must
// not overlap. Uniform keypoints are added to regions with too few ISS ones.
pcl::Indices detect_keypoints(const Cloud& cloud, const Normals& normals,
                              const std::vector<pcl::Indices>& regions, const Options& options);

// Row-major descriptors, one row of `dimension` floats per keypoint,
// L2-normalised. Keypoints whose descriptor is undefined are dropped from
// `keypoints` (in place), so rows and keypoints stay aligned.
struct Descriptors {
  int dimension = 0;
  std::vector<float> values;
  std::size_t rows() const { return dimension ? values.size() / dimension : 0; }
  const float* row(std::size_t i) const { return values.data() + i * dimension; }
};
Descriptors describe(const Cloud& cloud, const Normals& normals, pcl::Indices& keypoints,
                     const Options& options);

int descriptor_dimension(DescriptorKind kind);

}  // namespace sortcell::localfeatures::detail
