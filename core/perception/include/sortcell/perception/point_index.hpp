// Exact nearest neighbours of many points in one call: one nanoflann k-d tree searched
// on one thread. pcl::KdTreeFLANN enters an OpenMP region for every single query, which
// was most of an ICP's time on clusters of a few hundred points; FLANN's own single
// tree searched in batches cost 20 % more of the pose stage than nanoflann.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "sortcell/types.hpp"

namespace sortcell::perception {

class PointIndex {
 public:
  PointIndex();
  explicit PointIndex(const Cloud& cloud);
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;

  // Indexes the cloud's finite points; the others are never returned.
  void build(const Cloud& cloud);
  bool empty() const;

  // For each query point (x, y, z, x, y, z, ...; all finite) the index into the built
  // cloud of the nearest point, and the squared distance to it; -1 and FLT_MAX when
  // no point lies within squared distance `max_d2` (or the index is empty). A bound
  // makes the queries that have nothing near them cheap.
  void nearest(std::vector<float>& queries, std::vector<int>& index, std::vector<float>& d2,
               float max_d2 = std::numeric_limits<float>::infinity()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sortcell::perception
