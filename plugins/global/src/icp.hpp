// ICP (point to plane or point to point) of a small cluster onto a model cloud whose
// nearest-point grid, k-d tree and normals are built once per model (PCL's ICP would
// rebuild a tree per call).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <vector>

#include "sortcell/types.hpp"

namespace sortcell::global {

struct IcpOptions {
  int iterations = 15;
  double max_distance = 0.01;  // correspondences farther apart are ignored (m)
  bool rotate = true;          // false: translation only (symmetric models)
  // With rotate: turn only about this unit axis (model frame), e.g. the table's normal
  // for an object resting on it. Zero: any rotation.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  // Minimise the distances to the model's tangent planes at the nearest points instead
  // of to the points themselves: not bound to the model's point spacing, so the fit
  // does not snap to the model's samples and converges in fewer iterations.
  bool point_to_plane = false;
};

struct IcpResult {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // source -> model
  double rms = 0.0;                                             // of the inlier correspondences (m)
  double inlier_fraction = 0.0;
  // Truncated mean distance: inlier distances, max_distance for each outlier (m).
  // Compares hypotheses: lower is a better fit of the whole source.
  double cost = 0.0;
};

// A model built from views above a table has no underside. This is the model with it
// filled: its points above mid-height (between `bottom`, the table under the model, and
// its top point) mirrored below it, where no model point lies within 3 mm. Fruit are
// about as round below as above.
Cloud::ConstPtr with_underside(const Cloud& model, double bottom);

class ModelAligner {
 public:
  // The nearest-point grids are kept in `cache_dir`/global (empty: not kept).
  explicit ModelAligner(Cloud::ConstPtr model, std::filesystem::path cache_dir = {});
  ~ModelAligner();
  ModelAligner(ModelAligner&&) noexcept;
  ModelAligner& operator=(ModelAligner&&) noexcept;

  // Aligns `source` (already roughly in the model frame) to the model.
  IcpResult align(const Cloud& source, const IcpOptions& options) const;

  // Squared distance from each point (x, y, z, ...; model frame, finite) to the model.
  std::vector<float> squared_distances(std::vector<float> points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sortcell::global
