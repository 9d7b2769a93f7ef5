// The offline modelling step (`sortcell model build`): several views of one
// object, each a cloud with the pose of its camera in a common frame, are
// cleaned, segmented from the table, aligned and merged into an ObjectModel.
//
// Build config (YAML; paths relative to it):
//   id: my_apple
//   category: fruit
//   name: apple
//   colour: red
//   shape: sphere
//   symmetric: true
//   size_classes: {big: [0.072, 0.1], small: [0.05, 0.072]}
//   views:
//     - {cloud: view_0.pcd, pose: [16 numbers, row-major]}  # T_common_camera
//   # optional tuning, defaults below
//   voxel: 0.002              # m, leaf of the merged model
//   outlier_neighbours: 20    # statistical outlier removal: k
//   outlier_stddev: 2.0       #   and the std-dev multiplier
//   plane_distance: 0.005     # m, RANSAC table plane inlier distance
//   cluster_tolerance: 0.01   # m, Euclidean clustering
//   min_cluster_points: 50
//   object_hint: [0, 0, 0]    # common frame: the cluster nearest to it is the object
//   icp: true                 # refine each view against the merged model (kept only when
//                             # it halves the mean squared distance: round fruit let ICP slide)
//   icp_max_distance: 0.005   # m
//   smooth_radius: 0.005      # m, MLS (quadratic) over the merged views before measuring;
//                             # several times the sensor's depth spread, 0 = off
//   bottom_on_table: true     # the box reaches down to the table plane: the underside is
//                             # cut off with the table and unseen from above
//
// The common frame should have z up with the table at z = 0 (a turntable or
// checkerboard frame). The model frame is the common frame shifted so that
// the bounding box's centre lies above the origin (bottom at z = table height).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sortcell/result.hpp"
#include "sortcell/scene/model_library.hpp"

namespace sortcell::scene {

struct ModelView {
  std::filesystem::path cloud;
  Eigen::Isometry3d T_common_camera = Eigen::Isometry3d::Identity();
};

struct ModelBuildConfig {
  ObjectModel identity;        // id, category, name, colour, shape, symmetric, size_classes, extra
  std::vector<ModelView> views;
  double voxel = 0.002;
  int outlier_neighbours = 20;
  double outlier_stddev = 2.0;
  double plane_distance = 0.005;
  double cluster_tolerance = 0.01;
  int min_cluster_points = 50;
  Eigen::Vector3d object_hint = Eigen::Vector3d::Zero();
  bool icp = true;
  double icp_max_distance = 0.005;
  double smooth_radius = 0.005;  // MLS radius over the merged views; 0 = no smoothing
  bool bottom_on_table = true;  // the box's bottom is the table plane the object stands on
  std::filesystem::path file;
};

struct ViewReport {
  std::filesystem::path cloud;
  std::size_t input_points = 0;     // finite points read
  std::size_t object_points = 0;    // in the object's cluster
  double icp_fitness = -1.0;        // mean squared distance after ICP (m^2), -1 = not run
  Eigen::Vector3d icp_shift = Eigen::Vector3d::Zero();  // translation ICP applied (zero when
                                                        // its correction was not kept)
};

struct ModelBuildReport {
  std::vector<ViewReport> views;
  std::size_t model_points = 0;
  std::optional<double> table_height;  // when the box's bottom was set to the table plane
};

Result<ModelBuildConfig> read_model_build_config(const std::filesystem::path& path);
Result<ObjectModel> build_model(const ModelBuildConfig& config, ModelBuildReport* report = nullptr);

}  // namespace sortcell::scene
