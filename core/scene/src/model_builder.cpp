// The heavy PCL templates of the modelling step live in this one file.
#include "sortcell/scene/model_builder.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/icp.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/mls.h>

#include "sortcell/scene/cloud_io.hpp"
#include "yaml_util.hpp"

namespace sortcell::scene {
namespace {

using detail::diag;
using Point = pcl::PointXYZRGBA;

Cloud::Ptr finite_only(const Cloud& in) {
  auto out = std::make_shared<Cloud>();
  out->reserve(in.size());
  for (const auto& p : in) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out->push_back(p);
  }
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

Cloud::Ptr voxelise(const Cloud::ConstPtr& in, double leaf) {
  auto out = std::make_shared<Cloud>();
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(in);
  const float l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.filter(*out);
  return out;
}

Cloud::Ptr remove_outliers(const Cloud::ConstPtr& in, int k, double stddev) {
  if (static_cast<int>(in->size()) <= k) return std::make_shared<Cloud>(*in);
  auto out = std::make_shared<Cloud>();
  pcl::StatisticalOutlierRemoval<Point> sor;
  sor.setInputCloud(in);
  sor.setMeanK(k);
  sor.setStddevMulThresh(stddev);
  sor.filter(*out);
  return out;
}

// Removes the dominant plane (the table) and everything on its far side from the camera.
// `plane` receives it (normal towards the camera), or stays empty when there is none.
Cloud::Ptr remove_table(const Cloud::ConstPtr& in, double distance, const Eigen::Vector3f& camera,
                        std::optional<Eigen::Vector4f>& table) {
  pcl::SACSegmentation<Point> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(500);
  seg.setInputCloud(in);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  // A plane that holds few points is a face of the object, not the table.
  if (coefficients.values.size() != 4 || inliers.indices.size() < in->size() / 5) {
    return std::make_shared<Cloud>(*in);
  }
  Eigen::Vector4f plane(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                        coefficients.values[3]);
  plane /= plane.head<3>().norm();
  if (plane.head<3>().dot(camera) + plane[3] < 0) plane = -plane;  // normal towards the camera
  table = plane;
  auto out = std::make_shared<Cloud>();
  for (const auto& p : *in) {
    if (plane.head<3>().dot(p.getVector3fMap()) + plane[3] > static_cast<float>(distance)) {
      out->push_back(p);
    }
  }
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  return out;
}

// The Euclidean cluster whose centroid lies nearest to `hint`.
Cloud::Ptr object_cluster(const Cloud::ConstPtr& in, double tolerance, int min_points,
                          const Eigen::Vector3f& hint) {
  if (in->empty()) return std::make_shared<Cloud>();
  auto tree = std::make_shared<pcl::search::KdTree<Point>>();
  tree->setInputCloud(in);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<Point> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_points);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(in);
  ec.extract(clusters);
  const pcl::PointIndices* best = nullptr;
  float best_distance = std::numeric_limits<float>::infinity();
  for (const auto& c : clusters) {
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(*in, c, centroid);
    const float d = (centroid.head<3>() - hint).norm();
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  auto out = std::make_shared<Cloud>();
  if (best) pcl::copyPointCloud(*in, *best, *out);
  return out;
}

// Moves every point onto a quadratic surface fitted by least squares to its neighbours
// within `radius` (MLS): the depth noise of the views averages out instead of widening the
// box by its spread, and the misregistration between views averages too.
Cloud::Ptr smooth(const Cloud::ConstPtr& in, double radius) {
  auto out = std::make_shared<Cloud>();
  pcl::MovingLeastSquares<Point, Point> mls;
  mls.setInputCloud(in);
  mls.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
  mls.setSearchRadius(radius);
  mls.setPolynomialOrder(2);
  mls.setComputeNormals(false);
  mls.process(*out);
  return finite_only(*out);
}

// Mean squared distance from each source point to its nearest target point, over the
// pairs closer than `max_distance`; infinity when there are none.
double mean_squared_distance(const Cloud& source, const pcl::search::KdTree<Point>& tree,
                             double max_distance) {
  std::vector<int> index(1);
  std::vector<float> distance(1);
  double sum = 0;
  std::size_t n = 0;
  for (const auto& p : source) {
    if (tree.nearestKSearch(p, 1, index, distance) == 1 && distance[0] < max_distance * max_distance) {
      sum += distance[0];
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::infinity();
}

// Refines a view against the merged model by ICP. Round fruit let ICP slide along the
// surface without a better fit, so a correction is kept only when it clearly improves the
// fit (the view poses are trusted otherwise) and stays small.
void refine(const Cloud::Ptr& object, const Cloud::Ptr& merged, double max_distance,
            ViewReport& report) {
  pcl::search::KdTree<Point> tree;
  tree.setInputCloud(merged);
  const double before = mean_squared_distance(*object, tree, max_distance);
  pcl::IterativeClosestPoint<Point, Point> icp;
  icp.setInputSource(object);
  icp.setInputTarget(merged);
  icp.setMaxCorrespondenceDistance(max_distance);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-10);
  Cloud aligned;
  icp.align(aligned);
  if (!icp.hasConverged()) return;
  const Eigen::Matrix4f t = icp.getFinalTransformation();
  const double after = mean_squared_distance(aligned, tree, max_distance);
  report.icp_fitness = after;
  if (after < 0.5 * before && t.block<3, 1>(0, 3).norm() < 2 * max_distance) {
    *object = aligned;
    report.icp_shift = t.block<3, 1>(0, 3).cast<double>();
  }
}

Result<Eigen::Isometry3d> parse_pose(const std::string& file, const YAML::Node& node) {
  std::vector<double> values;
  if (node.IsSequence() && node.size() == 4 && node[0].IsSequence()) {
    for (const auto& row : node) {
      auto r = detail::get_numbers(file, row, "pose row");
      if (!r) return r.error();
      if (r->size() != 4) return make_error(diag(file, row, "pose row: expected 4 numbers"));
      values.insert(values.end(), r->begin(), r->end());
    }
  } else {
    auto r = detail::get_numbers(file, node, "pose");
    if (!r) return r.error();
    values = *r;
  }
  if (values.size() != 16) {
    return make_error(diag(file, node, "pose: expected 16 numbers (row-major 4x4, T_common_camera)"));
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = values[static_cast<std::size_t>(i)];
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6 ||
      (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3) {
    return make_error(diag(file, node, "pose: not a rigid transform"));
  }
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  return pose;
}

}  // namespace

Result<ModelBuildConfig> read_model_build_config(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto doc = detail::load_yaml_file(file);
  if (!doc) return doc.error();
  const YAML::Node& root = *doc;
  if (!root.IsMap()) return make_error(diag(file, root, "expected a map (id, name, views, ...)"));
  ModelBuildConfig c;
  c.file = path;
  static const char* kKeys[] = {"id", "category", "name", "colour", "shape", "symmetric",
                                "size_classes", "views", "voxel", "outlier_neighbours",
                                "outlier_stddev", "plane_distance", "cluster_tolerance",
                                "min_cluster_points", "object_hint", "icp", "icp_max_distance",
                                "bottom_on_table", "smooth_radius", "extra"};
  for (const auto& kv : root) {
    const auto key = kv.first.Scalar();
    if (std::none_of(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; })) {
      return make_error(diag(file, kv.first, "unknown key '" + key + "'"));
    }
  }
  for (const char* key : {"id", "name", "views"}) {
    if (!root[key]) return make_error(diag(file, root, std::string("missing key '") + key + "'"));
  }
  auto& m = c.identity;
  m.category = "fruit";
  for (auto [key, target] : {std::pair{"id", &m.id}, std::pair{"category", &m.category},
                             std::pair{"name", &m.name}, std::pair{"colour", &m.colour},
                             std::pair{"shape", &m.shape}}) {
    if (!root[key]) continue;
    auto s = detail::get_string(file, root[key], key);
    if (!s) return s.error();
    *target = *s;
  }
  if (root["symmetric"]) {
    auto b = detail::get_bool(file, root["symmetric"], "symmetric");
    if (!b) return b.error();
    m.symmetric = *b;
  }
  if (const auto classes = root["size_classes"]) {
    if (!classes.IsMap()) return make_error(diag(file, classes, "size_classes: expected a map"));
    for (const auto& kv : classes) {
      auto range = detail::get_numbers(file, kv.second, "size_classes");
      if (!range) return range.error();
      if (range->size() != 2 || (*range)[0] >= (*range)[1]) {
        return make_error(diag(file, kv.second, "size_classes: expected [min, max], min < max"));
      }
      m.size_classes.push_back({kv.first.Scalar(), (*range)[0], (*range)[1]});
    }
  }
  m.extra = YAML::Node(YAML::NodeType::Map);
  if (const auto extra = root["extra"]) {
    if (!extra.IsMap()) return make_error(diag(file, extra, "extra: expected a map"));
    for (const auto& kv : extra) m.extra[kv.first.Scalar()] = kv.second;
  }
  struct Number {
    const char* key;
    double* target;
    double min, max;
  } numbers[] = {{"voxel", &c.voxel, 0.0002, 0.05},
                 {"outlier_stddev", &c.outlier_stddev, 0.1, 10},
                 {"plane_distance", &c.plane_distance, 0.0005, 0.05},
                 {"cluster_tolerance", &c.cluster_tolerance, 0.001, 0.1},
                 {"icp_max_distance", &c.icp_max_distance, 0.0005, 0.05},
                 {"smooth_radius", &c.smooth_radius, 0, 0.05}};
  for (const auto& n : numbers) {
    if (!root[n.key]) continue;
    auto v = detail::get_number(file, root[n.key], n.key);
    if (!v) return v.error();
    if (*v < n.min || *v > n.max) {
      return make_error(diag(file, root[n.key],
                             fmt::format("{}: expected a value from {} to {}", n.key, n.min, n.max)));
    }
    *n.target = *v;
  }
  for (auto [key, target] : {std::pair{"outlier_neighbours", &c.outlier_neighbours},
                             std::pair{"min_cluster_points", &c.min_cluster_points}}) {
    if (!root[key]) continue;
    auto v = detail::get_number(file, root[key], key);
    if (!v) return v.error();
    if (*v < 1 || *v > 100000 || std::floor(*v) != *v) {
      return make_error(diag(file, root[key], std::string(key) + ": expected a positive integer"));
    }
    *target = static_cast<int>(*v);
  }
  for (auto [key, target] : {std::pair{"icp", &c.icp}, std::pair{"bottom_on_table", &c.bottom_on_table}}) {
    if (!root[key]) continue;
    auto b = detail::get_bool(file, root[key], key);
    if (!b) return b.error();
    *target = *b;
  }
  if (root["object_hint"]) {
    auto v = detail::get_numbers(file, root["object_hint"], "object_hint");
    if (!v) return v.error();
    if (v->size() != 3) return make_error(diag(file, root["object_hint"], "object_hint: expected [x, y, z]"));
    c.object_hint = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  }
  const auto views = root["views"];
  if (!views.IsSequence() || views.size() == 0) {
    return make_error(diag(file, views, "views: expected a list of {cloud, pose}"));
  }
  const auto base = path.parent_path();
  for (const auto& v : views) {
    if (!v.IsMap() || !v["cloud"] || !v["pose"]) {
      return make_error(diag(file, v, "view: expected {cloud: FILE.pcd, pose: [16 numbers]}"));
    }
    auto cloud = detail::get_string(file, v["cloud"], "cloud");
    if (!cloud) return cloud.error();
    auto pose = parse_pose(file, v["pose"]);
    if (!pose) return pose.error();
    std::filesystem::path p = *cloud;
    c.views.push_back({p.is_absolute() ? p : base / p, *pose});
  }
  return c;
}

Result<ObjectModel> build_model(const ModelBuildConfig& config, ModelBuildReport* report) {
  ModelBuildReport local;
  ModelBuildReport& rep = report ? *report : local;
  rep = {};
  const Eigen::Vector3f hint = config.object_hint.cast<float>();
  auto merged = std::make_shared<Cloud>();
  std::vector<double> table_heights;  // of the table under the object, common frame
  for (const auto& view : config.views) {
    ViewReport vr;
    vr.cloud = view.cloud;
    auto loaded = load_cloud(view.cloud);
    if (!loaded) return loaded.error();
    auto points = finite_only(**loaded);
    vr.input_points = points->size();
    const Eigen::Affine3f pose(view.T_common_camera.matrix().cast<float>());
    pcl::transformPointCloud(*points, *points, pose);
    auto cleaned = remove_outliers(voxelise(points, config.voxel / 2), config.outlier_neighbours,
                                   config.outlier_stddev);
    std::optional<Eigen::Vector4f> table;
    auto above = remove_table(cleaned, config.plane_distance, pose.translation(), table);
    if (table && std::abs((*table)[2]) > 0.95f) {  // a horizontal table of the common frame
      const auto& t = *table;
      table_heights.push_back(-(t[3] + t[0] * hint.x() + t[1] * hint.y()) / t[2]);
    }
    auto object = object_cluster(above, config.cluster_tolerance, config.min_cluster_points, hint);
    vr.object_points = object->size();
    if (object->empty()) {
      return make_error(Diagnostic{view.cloud.string(), 0, 0,
                                   "no object cluster of at least " +
                                       std::to_string(config.min_cluster_points) +
                                       " points above the table in this view"}
                            .format());
    }
    if (config.icp && !merged->empty()) refine(object, merged, config.icp_max_distance, vr);
    *merged += *object;
    rep.views.push_back(vr);
  }
  // Points seen from one view only, floating off the surface, go before measuring.
  merged = remove_outliers(merged, config.outlier_neighbours, config.outlier_stddev);
  // The size is measured on a smoothed copy; the model keeps the points as the sensor saw
  // them, since recognisers compare it with frames of that sensor (measured: the `global`
  // recogniser matched the smoothed apple with a third of the raw one's confidence).
  auto [extents, centre] =
      bounding_box(config.smooth_radius > 0 ? *smooth(merged, config.smooth_radius) : *merged);
  // The object stands on the table: its bottom, cut off with the table's inliers and out of
  // sight of cameras above the table, is the table plane — when that lies below the lowest
  // point seen by less than half the height seen (else the object is not on that table).
  if (config.bottom_on_table && !table_heights.empty()) {
    std::nth_element(table_heights.begin(), table_heights.begin() + table_heights.size() / 2,
                     table_heights.end());
    const double table_z = table_heights[table_heights.size() / 2];
    const double low = centre.z() - extents.z() / 2, high = centre.z() + extents.z() / 2;
    if (table_z < low) {
      extents.z() = high - table_z;
      centre.z() = (high + table_z) / 2;
      rep.table_height = table_z;
    }
  }
  const Eigen::Vector3f shift(-static_cast<float>(centre.x()), -static_cast<float>(centre.y()), 0);
  pcl::transformPointCloud(*merged, *merged, Eigen::Affine3f(Eigen::Translation3f(shift)));

  ObjectModel model = config.identity;
  model.cloud = voxelise(merged, config.voxel);
  model.extents = extents;
  model.box_centre = Eigen::Vector3d(0, 0, centre.z());
  for (auto& p : *model.cloud) p.a = 255;

  // Normals pointing away from the model's centre (the object is closed and roughly convex).
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<Point, pcl::Normal> ne;
  ne.setInputCloud(model.cloud);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
  ne.setRadiusSearch(3 * config.voxel);
  ne.compute(*normals);
  const Eigen::Vector3f middle = model.box_centre.cast<float>();
  for (std::size_t i = 0; i < normals->size(); ++i) {
    auto& n = (*normals)[i];
    if (!std::isfinite(n.normal_x)) continue;
    if (n.getNormalVector3fMap().dot((*model.cloud)[i].getVector3fMap() - middle) < 0) {
      n.getNormalVector3fMap() *= -1.0f;
    }
  }
  model.normals = normals;
  model.extra["built_from_views"] = static_cast<int>(config.views.size());
  rep.model_points = model.cloud->size();
  return model;
}

}  // namespace sortcell::scene
