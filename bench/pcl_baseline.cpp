// sortcell-bench-pcl-baseline: PCL's correspondence-grouping tutorial as a peer
// (pointclouds.org, "3D Object Recognition based on Correspondence Grouping"), with the
// tutorial's documented defaults: normals from 10 neighbours, uniform sampling 1 cm
// (model) and 3 cm (scene), SHOT352 with radius 2 cm, nearest-neighbour matches with a
// squared descriptor distance below 0.25, geometric consistency with 1 cm bins and a
// threshold of 5. Every model of the library is searched; every cluster is reported, as
// the tutorial does (no verification step). --work-area keeps only the scene points in
// that robot-frame box first, the crop sortcell's recognisers make to the cell's table.
//
//   sortcell-bench-pcl-baseline --models LIBRARY --camera camera.yaml --out MAP.xml
//                               [--work-area XMIN YMIN ZMIN XMAX YMAX ZMAX] SCENE.pcd
//
// Prints {"pipeline_ms", "cpu_ms", "model_ms", "stages": {...}, "instances"} on stdout. pipeline_ms
// is the scene's work (model descriptors are prepared first and timed as model_ms).
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/recognition/cg/geometric_consistency.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sortcell/perception/preprocess.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_library.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace {

using Point = pcl::PointXYZRGBA;
using Normals = pcl::PointCloud<pcl::Normal>;
using Descriptors = pcl::PointCloud<pcl::SHOT352>;
using Clock = std::chrono::steady_clock;

struct Params {  // the tutorial's defaults
  float model_ss = 0.01f, scene_ss = 0.03f, descr_rad = 0.02f, cg_size = 0.01f;
  float cg_thresh = 5.0f, match_sq_dist = 0.25f;
  int normal_k = 10;
};

struct Prepared {
  pcl::PointCloud<Point>::Ptr keypoints;
  Descriptors::Ptr descriptors;
};

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

// Normals, uniform sampling and SHOT352 at the sampled points: the tutorial's steps.
Prepared prepare(const pcl::PointCloud<Point>::Ptr& cloud, float leaf, const Params& p,
                 std::vector<std::pair<std::string, double>>* stages) {
  auto t = Clock::now();
  auto normals = std::make_shared<Normals>();
  pcl::NormalEstimationOMP<Point, pcl::Normal> norm_est;
  norm_est.setKSearch(p.normal_k);
  norm_est.setInputCloud(cloud);
  norm_est.compute(*normals);
  if (stages) stages->emplace_back("normals", ms_since(t));

  Prepared out;
  out.keypoints = std::make_shared<pcl::PointCloud<Point>>();
  pcl::UniformSampling<Point> sampling;
  sampling.setInputCloud(cloud);
  sampling.setRadiusSearch(leaf);
  sampling.filter(*out.keypoints);
  if (stages) stages->emplace_back("keypoints", ms_since(t));

  out.descriptors = std::make_shared<Descriptors>();
  pcl::SHOTEstimationOMP<Point, pcl::Normal, pcl::SHOT352> descr_est;
  descr_est.setRadiusSearch(p.descr_rad);
  descr_est.setInputCloud(out.keypoints);
  descr_est.setInputNormals(normals);
  descr_est.setSearchSurface(cloud);
  descr_est.compute(*out.descriptors);
  if (stages) stages->emplace_back("descriptors", ms_since(t));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PCL correspondence-grouping tutorial pipeline over a sortcell model library"};
  std::string models, camera_path, out, scene_path;
  Params p;
  app.add_option("--models", models, "Model library folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--camera", camera_path, "camera.yaml of the scene")->check(CLI::ExistingFile);
  app.add_option("--out", out, "Semantic map to write")->required();
  std::vector<double> box;
  app.add_option("--work-area", box, "Robot-frame box to keep: xmin ymin zmin xmax ymax zmax")
      ->expected(6);
  app.add_option("SCENE", scene_path, "Scene cloud")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  const auto fail = [](const std::string& m) {
    std::cerr << "sortcell-bench-pcl-baseline: error: " << m << '\n';
    return 1;
  };

  auto library = sortcell::scene::load_model_library(models);
  if (!library) return fail(library.message());
  sortcell::Camera camera;
  if (!camera_path.empty()) {
    auto c = sortcell::scene::read_camera_yaml(camera_path);
    if (!c) return fail(c.message());
    camera = *c;
  }
  auto loaded = sortcell::scene::load_cloud(scene_path);
  if (!loaded) return fail(loaded.message());

  auto t_model = Clock::now();
  std::vector<Prepared> prepared;
  for (const auto& m : library->models) {
    auto cloud = std::make_shared<pcl::PointCloud<Point>>(*m.cloud);
    prepared.push_back(prepare(cloud, p.model_ss, p, nullptr));
  }
  const double model_ms = ms_since(t_model);

  auto t = Clock::now();
  const auto t_start = t;
  const std::clock_t c_start = std::clock();
  std::vector<std::pair<std::string, double>> stages;
  auto scene = std::make_shared<pcl::PointCloud<Point>>();
  std::vector<int> kept;
  pcl::removeNaNFromPointCloud(**loaded, *scene, kept);
  // Cropped: the scene in the robot frame, so the poses found are robot-frame poses.
  Eigen::Isometry3d T_robot_scene = camera.T_robot_camera;
  if (!box.empty()) {
    namespace pp = sortcell::perception;
    const pp::WorkArea area{{box[0], box[1], box[2]}, {box[3], box[4], box[5]}};
    const auto robot = pp::to_robot_frame(*scene, camera.T_robot_camera);
    scene = pp::extract(*robot, pp::crop(*robot, area));
    T_robot_scene.setIdentity();
  }
  stages.emplace_back("preprocess", ms_since(t));
  const Prepared s = prepare(scene, p.scene_ss, p, &stages);

  sortcell::SemanticMap map;
  double matching_ms = 0, grouping_ms = 0;
  for (std::size_t mi = 0; mi < prepared.size(); ++mi) {
    const auto& model = library->models[mi];
    const auto& m = prepared[mi];
    auto t_match = Clock::now();
    auto corrs = std::make_shared<pcl::Correspondences>();
    pcl::KdTreeFLANN<pcl::SHOT352> match_search;
    match_search.setInputCloud(m.descriptors);
    std::vector<int> index(1);
    std::vector<float> sq_dist(1);
    for (std::size_t i = 0; i < s.descriptors->size(); ++i) {
      if (!std::isfinite(s.descriptors->at(i).descriptor[0])) continue;
      if (match_search.nearestKSearch(s.descriptors->at(i), 1, index, sq_dist) == 1 &&
          sq_dist[0] < p.match_sq_dist)
        corrs->emplace_back(index[0], static_cast<int>(i), sq_dist[0]);
    }
    matching_ms += ms_since(t_match);

    std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> poses;
    std::vector<pcl::Correspondences> clustered;
    pcl::GeometricConsistencyGrouping<Point, Point> gc;
    gc.setGCSize(p.cg_size);
    gc.setGCThreshold(p.cg_thresh);
    gc.setInputCloud(m.keypoints);
    gc.setSceneCloud(s.keypoints);
    gc.setModelSceneCorrespondences(corrs);
    gc.recognize(poses, clustered);
    grouping_ms += ms_since(t_match);

    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Eigen::Isometry3d T_scene_model(poses[k].cast<double>());
      const Eigen::Isometry3d T = T_robot_scene * T_scene_model;
      sortcell::SceneObject o;
      o.id = static_cast<int>(map.objects.size()) + 1;
      o.category = model.category, o.name = model.name, o.colour = model.colour;
      o.shape = model.shape, o.model = model.id;
      o.pose.linear() = T.linear();
      o.pose.translation() = T * model.box_centre;
      o.extents = model.extents;
      o.confidence = std::min(1.0, static_cast<double>(clustered[k].size()) / 50.0);
      map.objects.push_back(o);
    }
  }
  stages.emplace_back("matching", matching_ms);
  stages.emplace_back("hypotheses", grouping_ms);
  const double pipeline_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - c_start) / CLOCKS_PER_SEC;
  if (auto st = sortcell::scene::write_semantic_map(out, map); !st) return fail(st.message());

  nlohmann::json j = {{"pipeline_ms", pipeline_ms},
                      {"cpu_ms", cpu_ms},
                      {"model_ms", model_ms},
                      {"instances", map.objects.size()},
                      {"scene_keypoints", s.keypoints->size()}};
  for (const auto& [name, ms] : stages) j["stages"][name] = ms;
  std::cout << j.dump() << '\n';
  return 0;
}
