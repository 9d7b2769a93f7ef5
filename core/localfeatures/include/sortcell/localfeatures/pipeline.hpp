// The local-feature recognition pipeline shared by the `cshot` and `fpfh`
// recognisers (the paper's method): keypoints on the pre-processed scene,
// local descriptors, descriptor matching against every model, transformation
// hypotheses by correspondence RANSAC, ICP refinement, and verification that
// resolves hypotheses claiming the same points. The descriptor is the only
// difference between the two plugins.
#pragma once

#include <pcl/types.h>
#include <spdlog/logger.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::localfeatures {

enum class DescriptorKind {
  ColorShot,  // SHOTColorEstimationOMP (SHOT1344: 352 shape + 992 colour bins)
  Fpfh,       // FPFHEstimationOMP (33 bins)
};
const char* to_string(DescriptorKind kind);

enum class KeypointMethod {
  Iss,      // ISSKeypoint3D; falls back to uniform when a region yields too few
  Uniform,  // one point per cell of a `keypoint_spacing` grid
};

// Every threshold of the pipeline. Distances in metres.
struct Options {
  DescriptorKind descriptor = DescriptorKind::ColorShot;

  // Pre-processing (on the scene, in the robot frame).
  bool crop_to_table = true;  // keep the cell's work area only
  double crop_below = 0.02;   // ... from this far under the table top
  double crop_above = 0.30;   // ... to this far over it
  bool remove_plane = true;   // RANSAC fit and removal of the table plane
  double plane_distance = 0.008;
  double plane_max_tilt_deg = 15.0;  // <= 0: any plane (clouds without a known up axis)
  double min_height = 0.006;         // points closer to the plane than this are table
  double voxel = 0.004;              // voxel-grid leaf, scene and models alike
  int outlier_k = 12;                // statistical outlier removal neighbours, 0 = off
  double outlier_stddev = 2.5;
  double cluster_tolerance = 0.008;  // 0 = no clustering: one region for all points
  int cluster_min_points = 80;       // full-resolution points of a cluster worth recognising
  int cluster_max_points = 200000;

  // Features.
  double normal_radius = 0.012;
  KeypointMethod keypoints = KeypointMethod::Iss;
  double iss_salient_radius = 0.018;
  double iss_nonmax_radius = 0.010;
  double iss_threshold21 = 0.975;
  double iss_threshold32 = 0.975;
  int iss_min_neighbours = 5;
  double keypoint_spacing = 0.008;  // uniform keypoints (and the ISS fallback)
  int min_region_keypoints = 30;    // fewer ISS keypoints in a region: add uniform ones
  int max_region_keypoints = 100;   // at most this many described per region (evenly chosen)
  double descriptor_radius = 0.03;
  int threads = 1;  // OpenMP threads of normals, ISS and descriptors

  // Matching: descriptors are L2-normalised, distances are squared.
  double match_distance = 0.5;
  int match_neighbours = 2;  // model descriptors tried per scene descriptor
  int candidate_models = 0;  // models tried per region, best matched first; 0 = all

  // Hypotheses: correspondence RANSAC with polygon pre-rejection.
  int ransac_iterations = 2000;
  double ransac_inlier_distance = 0.008;
  double edge_similarity = 0.85;  // sample edge lengths in model and scene agree to this ratio
  int min_correspondences = 3;
  int min_inliers = 4;
  int upright_hypotheses = 8;  // also try the model standing on the table at this many turns
  int hypotheses = 4;          // distinct poses refined and verified per region and model
  std::uint32_t seed = 7;
  int max_instances = 4;         // objects looked for in one cluster
  int min_instance_points = 20;  // fewer free (voxelled) points left: no further instance

  // Refinement: ICP of the scene region onto the model.
  int icp_iterations = 30;
  double icp_max_distance = 0.012;
  bool estimate_scale = false;  // similarity ICP: measures the object's size
  double min_scale = 0.7;
  double max_scale = 1.4;
  // Every hypothesis is first refined and scored on this many region points with
  // this many ICP iterations; the `refine_best` best are refined and verified fully.
  int coarse_points = 150;
  int coarse_iterations = 10;
  int refine_best = 2;

  // Verification.
  double verify_distance = 0.006;
  double min_support = 0.55;       // fraction of the region's points the model explains
  double min_visible = 0.40;       // fraction of the model's visible points found in the scene
  double visible_min_cos = 0.3;    // a model point faces the camera above this cosine
  double colour_weight = 0.4;      // share of colour agreement in the fitness (coloured models)
  double colour_tolerance = 0.15;  // distance of mean chromaticities (r, g, b)/(r+g+b) scoring zero
  double scale_sigma = 0.25;  // size prior: spread of log(scale) among models' rivals; 0 = none
  double min_fitness = 0.5;
  double max_overlap = 0.3;  // a hypothesis whose support is claimed more than this loses
};

// One object model: its cloud in its own frame (any density; voxelled like the scene).
struct Model {
  std::string id;
  Cloud::ConstPtr cloud;
};

struct Detection {
  std::size_t model = 0;  // index into the models given to Pipeline::create
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model frame -> robot frame
  double scale = 1.0;                                      // measured size relative to the model
  double fitness = 0.0;                                    // 0..1
  double support = 0.0;                                    // fraction of the region explained
  double visible = 0.0;                                    // fraction of the visible model found
  double rmse = 0.0;                                       // of the supporting points (m)
  double colour = 1.0;  // 0..1 chromaticity agreement with the model (1: model has no colour)
  Eigen::Vector3d mean_rgb = Eigen::Vector3d::Zero();      // 0..1, of the supporting scene points
  Cloud::Ptr support_points;  // the scene points (robot frame) that support it
};

struct Output {
  std::vector<Detection> detections;
  std::vector<Cloud::Ptr> unmatched;  // regions (robot frame) no model explains
  std::vector<std::pair<std::string, double>> stage_ms;
};

struct ModelFeatures;  // keypoints, descriptors and search structures of one model

class Pipeline {
 public:
  // Computes the features of every model, or reads them from `cache_dir` (empty: no cache).
  static Result<std::unique_ptr<Pipeline>> create(const Options& options, std::vector<Model> models,
                                                  const std::filesystem::path& cache_dir,
                                                  std::shared_ptr<spdlog::logger> logger);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // `robot_cloud`: the scene in the robot frame (organised or not, NaN allowed);
  // `viewpoint`: the camera position in that frame; `cell`: the work area (crop).
  Result<Output> run(const Cloud& robot_cloud, const Eigen::Vector3d& viewpoint,
                     const CellGeometry& cell) const;

  const Options& options() const { return options_; }
  const std::vector<Model>& models() const { return models_; }
  // Keypoints found on a model (for logs and tests).
  std::size_t model_keypoints(std::size_t model) const;

 private:
  Pipeline() = default;
  Options options_;
  std::vector<Model> models_;
  std::vector<std::unique_ptr<ModelFeatures>> features_;
  std::shared_ptr<spdlog::logger> log_;
};

}  // namespace sortcell::localfeatures
