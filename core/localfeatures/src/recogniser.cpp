#include "sortcell/localfeatures/recogniser.hpp"

#include <algorithm>
#include <numeric>

#include "sortcell/perception/colour.hpp"
#include "sortcell/scene/cloud_io.hpp"

namespace sortcell::localfeatures {
namespace {

// One row per numeric option: its parameter name, where it goes, range and meaning.
struct DoubleParam {
  const char* name;
  double Options::*field;
  double min, max;
  const char* description;
};
struct IntParam {
  const char* name;
  int Options::*field;
  int min, max;
  const char* description;
};
struct BoolParam {
  const char* name;
  bool Options::*field;
  const char* description;
};

const std::vector<DoubleParam>& double_params() {
  static const std::vector<DoubleParam> table = {
      {"crop_below", &Options::crop_below, 0.0, 0.5,
       "work area starts this far under the table top (m)"},
      {"crop_above", &Options::crop_above, 0.01, 2.0,
       "work area ends this far over the table top (m)"},
      {"plane_distance", &Options::plane_distance, 0.001, 0.05, "table plane inlier distance (m)"},
      {"plane_max_tilt_deg", &Options::plane_max_tilt_deg, 0.0, 90.0,
       "table plane tilt from robot z; 0 = any plane"},
      {"min_height", &Options::min_height, 0.0, 0.1,
       "points lower than this over the table are table (m)"},
      {"voxel", &Options::voxel, 0.001, 0.05, "voxel grid leaf of scene and models (m)"},
      {"outlier_stddev", &Options::outlier_stddev, 0.1, 10.0,
       "statistical outlier removal: standard deviations"},
      {"cluster_tolerance", &Options::cluster_tolerance, 0.0, 0.1,
       "largest gap inside one object (m); 0 = no clustering"},
      {"normal_radius", &Options::normal_radius, 0.002, 0.1, "normal estimation radius (m)"},
      {"iss_salient_radius", &Options::iss_salient_radius, 0.002, 0.2, "ISS salient radius (m)"},
      {"iss_nonmax_radius", &Options::iss_nonmax_radius, 0.001, 0.2,
       "ISS non-maximum suppression radius (m)"},
      {"iss_threshold21", &Options::iss_threshold21, 0.1, 1.0, "ISS eigenvalue ratio 2/1 bound"},
      {"iss_threshold32", &Options::iss_threshold32, 0.1, 1.0, "ISS eigenvalue ratio 3/2 bound"},
      {"keypoint_spacing", &Options::keypoint_spacing, 0.001, 0.1, "grid of uniform keypoints (m)"},
      {"descriptor_radius", &Options::descriptor_radius, 0.005, 0.2,
       "descriptor support radius (m)"},
      {"match_distance", &Options::match_distance, 0.0, 4.0,
       "largest squared distance of matched (unit) descriptors"},
      {"ransac_inlier_distance", &Options::ransac_inlier_distance, 0.001, 0.1,
       "RANSAC inlier distance (m)"},
      {"edge_similarity", &Options::edge_similarity, 0.0, 1.0,
       "RANSAC sample pre-rejection: edge length ratio"},
      {"icp_max_distance", &Options::icp_max_distance, 0.001, 0.1,
       "ICP correspondence distance (m)"},
      {"min_scale", &Options::min_scale, 0.1, 1.0, "smallest measured size relative to the model"},
      {"max_scale", &Options::max_scale, 1.0, 10.0, "largest measured size relative to the model"},
      {"verify_distance", &Options::verify_distance, 0.001, 0.05,
       "a scene point supports a model within this (m)"},
      {"min_support", &Options::min_support, 0.0, 1.0,
       "fraction of a region the model must explain"},
      {"min_visible", &Options::min_visible, 0.0, 1.0,
       "fraction of the model's camera-facing points seen"},
      {"visible_min_cos", &Options::visible_min_cos, -1.0, 1.0,
       "a model point faces the camera above this cosine"},
      {"colour_weight", &Options::colour_weight, 0.0, 1.0,
       "share of colour agreement in the fitness"},
      {"colour_tolerance", &Options::colour_tolerance, 0.01, 1.5,
       "distance of mean chromaticities that scores zero colour agreement"},
      {"scale_sigma", &Options::scale_sigma, 0.0, 10.0,
       "size prior: standard deviation of log(scale) when models compete; 0 = none"},
      {"min_fitness", &Options::min_fitness, 0.0, 1.0, "smallest fitness of an accepted object"},
      {"max_overlap", &Options::max_overlap, 0.0, 1.0,
       "largest share of a hypothesis' support already claimed"},
  };
  return table;
}

const std::vector<IntParam>& int_params() {
  static const std::vector<IntParam> table = {
      {"outlier_k", &Options::outlier_k, 0, 100, "statistical outlier removal neighbours; 0 = off"},
      {"cluster_min_points", &Options::cluster_min_points, 1, 1000000,
       "smallest region (full-resolution points)"},
      {"cluster_max_points", &Options::cluster_max_points, 1, 10000000,
       "largest region (full-resolution points)"},
      {"iss_min_neighbours", &Options::iss_min_neighbours, 1, 1000, "ISS minimum neighbours"},
      {"min_region_keypoints", &Options::min_region_keypoints, 0, 10000,
       "fewer ISS keypoints in a region: add uniform ones"},
      {"max_region_keypoints", &Options::max_region_keypoints, 0, 100000,
       "keypoints described per region; 0 = all"},
      {"threads", &Options::threads, 1, 64, "OpenMP threads of normals, ISS and descriptors"},
      {"match_neighbours", &Options::match_neighbours, 1, 20,
       "model descriptors tried per scene descriptor"},
      {"candidate_models", &Options::candidate_models, 0, 1000,
       "models tried per region, best matched first; 0 = all"},
      {"ransac_iterations", &Options::ransac_iterations, 1, 1000000,
       "RANSAC iterations per region and model"},
      {"min_correspondences", &Options::min_correspondences, 3, 10000,
       "fewer correspondences: model not tried"},
      {"min_inliers", &Options::min_inliers, 3, 10000, "smallest RANSAC consensus"},
      {"upright_hypotheses", &Options::upright_hypotheses, 0, 64,
       "turns of the model standing on the table also tried; 0 = off"},
      {"hypotheses", &Options::hypotheses, 1, 100,
       "distinct poses refined and verified per region and model"},
      {"max_instances", &Options::max_instances, 1, 100, "objects looked for in one region"},
      {"icp_iterations", &Options::icp_iterations, 0, 1000, "ICP iterations"},
      {"min_instance_points", &Options::min_instance_points, 1, 100000,
       "fewer free voxelled points in a region: no further object"},
      {"coarse_points", &Options::coarse_points, 0, 100000,
       "region points of the coarse ICP and score of every hypothesis; 0 = all"},
      {"coarse_iterations", &Options::coarse_iterations, 0, 1000,
       "ICP iterations of the coarse pass"},
      {"refine_best", &Options::refine_best, 1, 100,
       "best coarse hypotheses refined and verified fully"},
  };
  return table;
}

const std::vector<BoolParam>& bool_params() {
  static const std::vector<BoolParam> table = {
      {"crop_to_table", &Options::crop_to_table, "keep only the cell's work area over the table"},
      {"remove_plane", &Options::remove_plane, "find and remove the table plane"},
      {"estimate_scale", &Options::estimate_scale, "similarity ICP: measure each object's size"},
  };
  return table;
}

Options defaults(DescriptorKind kind) {
  Options o;
  o.descriptor = kind;
  return o;
}

}  // namespace

ParamSpecs parameters(DescriptorKind kind) {
  const Options o = defaults(kind);
  ParamSpecs specs = {
      required(param_path("models", std::nullopt, "model library folder")),
      param_strings("categories", {}, "library categories to look for; empty = all"),
      param_strings("model_ids", {}, "library models to look for, by id; empty = all"),
      param_string("keypoints", "iss", "keypoint detector", {"iss", "uniform"}),
      param_int("seed", o.seed, 0, 2147483647, "RANSAC and k-d tree seed"),
      param_bool("report_unknown", true, "report regions no model explains as name 'unknown'"),
  };
  for (const auto& p : bool_params())
    specs.push_back(param_bool(p.name, o.*p.field, p.description));
  for (const auto& p : int_params())
    specs.push_back(param_int(p.name, o.*p.field, p.min, p.max, p.description));
  for (const auto& p : double_params())
    specs.push_back(param_double(p.name, o.*p.field, p.min, p.max, p.description));
  return specs;
}

LocalFeatureRecogniser::~LocalFeatureRecogniser() = default;

Status LocalFeatureRecogniser::on_configure(const Context& context, const Params& params) {
  Options o = defaults(kind_);
  for (const auto& p : bool_params())
    if (params.has(p.name)) o.*p.field = params.get_bool(p.name);
  for (const auto& p : int_params())
    if (params.has(p.name)) o.*p.field = static_cast<int>(params.get_int(p.name));
  for (const auto& p : double_params())
    if (params.has(p.name)) o.*p.field = params.get_double(p.name);
  if (params.has("keypoints"))
    o.keypoints =
        params.get_string("keypoints") == "uniform" ? KeypointMethod::Uniform : KeypointMethod::Iss;
  if (params.has("seed")) o.seed = static_cast<std::uint32_t>(params.get_int("seed"));
  if (params.has("report_unknown")) report_unknown_ = params.get_bool("report_unknown");
  if (o.min_scale > o.max_scale) return make_error("min_scale is larger than max_scale");

  const auto dir = params.get_path("models");
  auto library = scene::load_model_library(dir);
  if (!library) return library.error();
  library_ = std::move(*library);
  std::vector<std::string> categories, ids;
  if (params.has("categories")) categories = params.get_strings("categories");
  if (params.has("model_ids")) ids = params.get_strings("model_ids");
  auto listed = [](const std::vector<std::string>& list, const std::string& value) {
    return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
  };
  std::vector<Model> models;
  used_.clear();
  for (const auto& m : library_.models) {
    if (!listed(categories, m.category) || !listed(ids, m.id)) continue;
    used_.push_back(&m);
    models.push_back({m.id, m.cloud});
  }
  if (models.empty())
    return make_error("model library '" + dir.string() + "' holds no model" +
                      (categories.empty() && ids.empty() ? std::string() : " of those asked for"));
  auto pipeline = Pipeline::create(o, std::move(models), context.cache_dir, context.logger);
  if (!pipeline) return make_error(dir.string() + ": " + pipeline.message());
  pipeline_ = std::move(*pipeline);
  log().info("{} models, descriptor {}", used_.size(), to_string(kind_));
  return {};
}

void LocalFeatureRecogniser::on_shutdown() noexcept { pipeline_.reset(); }

namespace {

perception::Indices all_of(const Cloud& cloud) {
  perception::Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace

SceneObject to_scene_object(const Detection& d, const scene::ObjectModel& model) {
  SceneObject o;
  o.category = model.category;
  o.name = model.name;
  o.shape = model.shape;
  o.model = model.id;
  o.colour = perception::measure_colour(*d.support_points, all_of(*d.support_points)).word;
  o.pose.linear() = d.pose.linear();
  o.pose.translation() = d.pose * (d.scale * model.box_centre);
  o.extents = model.extents * d.scale;
  o.size_class = model.size_class_of(o.extents.maxCoeff());
  o.confidence = std::clamp(d.fitness, 0.0, 1.0);
  o.extra["support"] = std::to_string(d.support);
  o.extra["visible"] = std::to_string(d.visible);
  o.extra["rmse"] = std::to_string(d.rmse);
  return o;
}

Result<Recognition> LocalFeatureRecogniser::do_recognise(const Frame& frame) {
  const std::string origin = frame.origin.empty() ? "frame" : frame.origin;
  if (!frame.cloud) return make_error(origin + ": no cloud");
  if (scene::count_finite(*frame.cloud) == 0) return Recognition{};
  if (kind_ == DescriptorKind::ColorShot &&
      std::none_of(frame.cloud->begin(), frame.cloud->end(),
                   [](const auto& p) { return p.r || p.g || p.b; }))
    return make_error(origin +
                      ": the cloud has no colour; the cshot recogniser needs RGB (use fpfh)");
  const auto robot = scene::to_robot_frame(*frame.cloud, frame.camera);
  const CellGeometry cell = context().cell ? *context().cell : CellGeometry{};
  auto out = pipeline_->run(*robot, frame.camera.T_robot_camera.translation(), cell);
  if (!out) return make_error(origin + ": " + out.message());

  Recognition recognition;
  recognition.stage_ms = out->stage_ms;
  int id = 0;
  for (const auto& d : out->detections) {
    SceneObject o = to_scene_object(d, *used_[d.model]);
    o.id = ++id;
    recognition.objects.push_back(std::move(o));
  }
  if (report_unknown_) {
    for (const auto& region : out->unmatched) {
      const auto [extents, centre] = scene::bounding_box(*region);
      SceneObject o;
      o.id = ++id;
      o.category = "unknown";
      o.name = "unknown";
      o.colour = perception::measure_colour(*region, all_of(*region)).word;
      o.pose.translation() = centre;
      o.extents = extents;
      recognition.objects.push_back(std::move(o));
    }
  }
  return recognition;
}

}  // namespace sortcell::localfeatures
