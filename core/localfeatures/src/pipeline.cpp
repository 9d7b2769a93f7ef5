#include "sortcell/localfeatures/pipeline.hpp"

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "model_features.hpp"
#include "sortcell/perception/preprocess.hpp"

namespace sortcell::localfeatures {

const char* to_string(DescriptorKind kind) {
  return kind == DescriptorKind::ColorShot ? "cshot" : "fpfh";
}

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Adds the time of a scope to one stage of the output.
class StageTimer {
 public:
  StageTimer(double& total) : total_(total), start_(Clock::now()) {}
  ~StageTimer() { total_ += ms_since(start_); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& total_;
  Clock::time_point start_;
};

Eigen::Vector3d rgb_of(const pcl::PointXYZRGBA& p) {
  return Eigen::Vector3d(p.r, p.g, p.b) / 255.0;
}

// Colour carries information only when it varies: files without colour load
// black, and some store one constant value for every point.
bool has_colour(const Cloud& cloud) {
  if (cloud.empty()) return false;
  const std::uint32_t first = cloud[0].rgba & 0xffffffu;
  return std::any_of(cloud.begin(), cloud.end(),
                     [&](const auto& p) { return (p.rgba & 0xffffffu) != first; });
}

// The rows of `d` as a row-major matrix (no copy).
Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
descriptor_matrix(const detail::Descriptors& d) {
  return {d.values.data(), static_cast<Eigen::Index>(d.rows()), d.dimension};
}

ModelFeatures compute_model(const Model& model, const Options& options) {
  ModelFeatures f;
  const auto all = perception::finite_points(*model.cloud);
  f.cloud = perception::voxel_grid(*model.cloud, all, options.voxel);
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid(*f.cloud, centroid);
  f.normals = detail::estimate_normals(*f.cloud, options.normal_radius, centroid.head<3>(), true,
                                       options.threads);
  pcl::Indices region(f.cloud->size());
  std::iota(region.begin(), region.end(), 0);
  f.keypoints = detail::detect_keypoints(*f.cloud, *f.normals, {region}, options);
  f.descriptors = detail::describe(*f.cloud, *f.normals, f.keypoints, options);
  f.coloured = has_colour(*f.cloud);
  return f;
}

// Umeyama's closed form; 3 x N columns.
Eigen::Matrix4d fit(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, bool scaling) {
  return Eigen::umeyama(from, to, scaling);
}

struct Correspondence {
  int scene = 0;  // index into the scene cloud
  int model = 0;  // index into the model cloud
};

struct Hypothesis {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  // model -> scene
  int inliers = 0;
};

// The rigid transform of `from` onto `to` and the inliers of the correspondences.
struct Consensus {
  Eigen::Matrix4d T;
  int inliers;
};

// Correspondence RANSAC with pre-rejection of samples whose edge lengths disagree.
// Returns up to `o.hypotheses` distinct hypotheses, most inliers first: on smooth,
// symmetric objects the largest consensus is not always the right pose.
std::vector<Hypothesis> ransac(const std::vector<Correspondence>& corrs, const Cloud& scene,
                               const Cloud& model, const Options& o, std::uint32_t seed) {
  const int n = static_cast<int>(corrs.size());
  if (n < 3) return {};
  std::vector<Eigen::Vector3d> src(n), dst(n);
  for (int i = 0; i < n; ++i) {
    src[i] = model[corrs[i].model].getVector3fMap().cast<double>();
    dst[i] = scene[corrs[i].scene].getVector3fMap().cast<double>();
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  const double min_edge = 2.0 * o.voxel;
  const double inlier2 = o.ransac_inlier_distance * o.ransac_inlier_distance;
  auto similar = [&](int a, int b) {
    const double ds = (src[a] - src[b]).norm(), dd = (dst[a] - dst[b]).norm();
    return std::min(ds, dd) >= min_edge && std::min(ds, dd) >= o.edge_similarity * std::max(ds, dd);
  };
  auto inliers_of = [&](const Eigen::Matrix4d& T, std::vector<int>* in) {
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = T.topRightCorner<3, 1>();
    int count = 0;
    for (int c = 0; c < n; ++c) {
      if ((R * src[c] + t - dst[c]).squaredNorm() >= inlier2) continue;
      ++count;
      if (in) in->push_back(c);
    }
    return count;
  };
  std::vector<Hypothesis> found;
  Eigen::Matrix3d a, b;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const int i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    if (!similar(i, j) || !similar(j, k) || !similar(i, k)) continue;
    a << src[i], src[j], src[k];
    b << dst[i], dst[j], dst[k];
    const Eigen::Matrix4d T = fit(a, b, false);
    const int inliers = inliers_of(T, nullptr);
    if (inliers >= o.min_inliers) found.push_back({T, inliers});
    if (inliers == n) break;
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& x, const auto& y) { return x.inliers > y.inliers; });
  // Distinct poses only: a model centre that moved, or a rotation that changed.
  std::vector<Hypothesis> best;
  const Eigen::Vector3d centre =
      std::accumulate(src.begin(), src.end(), Eigen::Vector3d(0, 0, 0)) / n;
  for (const auto& h : found) {
    if (static_cast<int>(best.size()) >= o.hypotheses) break;
    const bool repeated = std::any_of(best.begin(), best.end(), [&](const Hypothesis& other) {
      const Eigen::Vector3d moved =
          (h.T * centre.homogeneous()).head<3>() - (other.T * centre.homogeneous()).head<3>();
      const Eigen::AngleAxisd turn(
          Eigen::Matrix3d(h.T.topLeftCorner<3, 3>().transpose() * other.T.topLeftCorner<3, 3>()));
      return moved.norm() < o.ransac_inlier_distance && turn.angle() < 0.35;
    });
    if (!repeated) best.push_back(h);
  }
  // Least squares on the inliers of each.
  for (auto& h : best) {
    std::vector<int> in;
    inliers_of(h.T, &in);
    Eigen::Matrix3Xd from(3, in.size()), to(3, in.size());
    for (std::size_t c = 0; c < in.size(); ++c) from.col(c) = src[in[c]], to.col(c) = dst[in[c]];
    h.T = fit(from, to, false);
  }
  return best;
}

// Direction (angle about z) of the largest spread of points in the plane.
double principal_angle(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(cov);
  const Eigen::Vector2d axis = eigen.eigenvectors().col(1);  // largest eigenvalue
  return std::atan2(axis.y(), axis.x());
}

// Poses of a model standing upright on the table under a region: the model's
// bottom on the region's lowest point, its centre behind the visible surface,
// at evenly spaced turns about z. Table scenes only (robot z up).
std::vector<Hypothesis> upright_poses(const Cloud& scene, const pcl::Indices& region,
                                      const Cloud& model, const Eigen::Vector3d& viewpoint,
                                      const Options& o) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double lowest = std::numeric_limits<double>::max();
  for (int i : region) {
    centroid += scene[i].getVector3fMap().cast<double>();
    lowest = std::min(lowest, static_cast<double>(scene[i].z));
  }
  centroid /= static_cast<double>(region.size());
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(model, lo, hi);
  const Eigen::Vector3d model_centre = (0.5f * (lo + hi)).head<3>().cast<double>();
  const double radius = 0.25 * ((hi - lo).x() + (hi - lo).y());
  Eigen::Vector3d away = centroid - viewpoint;
  away.z() = 0;
  if (away.norm() > 1e-9) away.normalize();
  Eigen::Vector3d target = centroid + 0.5 * radius * away;
  // The first turn lays the model's long horizontal axis along the region's: an
  // elongated fruit then starts within reach of ICP, a round one loses nothing.
  std::vector<Eigen::Vector2d> scene_xy, model_xy;
  for (int i : region) scene_xy.emplace_back(scene[i].x, scene[i].y);
  for (const auto& p : model) model_xy.emplace_back(p.x, p.y);
  const double first = principal_angle(scene_xy) - principal_angle(model_xy);
  std::vector<Hypothesis> out;
  for (int k = 0; k < o.upright_hypotheses; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(first + 2.0 * M_PI * k / o.upright_hypotheses, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R;
    Eigen::Vector3d t = target - R * model_centre;
    t.z() = lowest - lo.z();
    T.topRightCorner<3, 1>() = t;
    out.push_back({T, 0});
  }
  return out;
}

// ICP of the region's points onto the model (every visible scene point has a
// partner on a whole model, not the other way round). Returns model -> scene.
Eigen::Matrix4d refine(const Cloud& scene, const pcl::Indices& region, const ModelFeatures& model,
                       const Eigen::Matrix4d& model_to_scene, const Options& o) {
  Eigen::Matrix4d T = model_to_scene.inverse();  // scene -> model
  const double max2 = o.icp_max_distance * o.icp_max_distance;
  std::vector<float> queries;
  std::vector<int> nn;
  std::vector<float> d2;
  for (int it = 0; it < o.icp_iterations; ++it) {
    std::vector<Eigen::Vector3d> moved;
    queries.clear();
    for (int i : region) {
      const Eigen::Vector3d p =
          (T * scene[i].getVector3fMap().cast<double>().homogeneous()).head<3>();
      if (!p.allFinite()) continue;  // a NaN scene point (the k-d tree asserts on it)
      moved.push_back(p);
      queries.insert(queries.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z())});
    }
    model.points.nearest(queries, nn, d2);
    std::vector<Eigen::Vector3d> from, to;
    for (std::size_t c = 0; c < moved.size(); ++c) {
      if (nn[c] < 0 || d2[c] > max2) continue;
      from.push_back(moved[c]);
      to.push_back((*model.cloud)[nn[c]].getVector3fMap().cast<double>());
    }
    if (from.size() < 3) break;
    Eigen::Matrix3Xd a(3, from.size()), b(3, from.size());
    for (std::size_t c = 0; c < from.size(); ++c) a.col(c) = from[c], b.col(c) = to[c];
    // Rigid first: a similarity fit from far off shrinks or grows the model onto
    // a partial view (a flat banana ran to the scale bound); scale once it is close.
    const bool scaling = o.estimate_scale && 4 * it >= 3 * o.icp_iterations;
    Eigen::Matrix4d delta = fit(a, b, scaling);
    if (!delta.allFinite()) break;  // degenerate correspondences: keep the last pose
    T = delta * T;
    if (o.estimate_scale) {  // keep the measured size within its bounds
      const double s = std::cbrt(T.topLeftCorner<3, 3>().determinant());
      const double clamped = std::clamp(s, 1.0 / o.max_scale, 1.0 / o.min_scale);
      if (clamped != s) T.topLeftCorner<3, 3>() *= clamped / s;
    }
    const double move = delta.topRightCorner<3, 1>().norm() +
                        (delta.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm();
    if (move < 1e-6) break;
  }
  return T.inverse();
}

// At most `count` of `points`, evenly strided (deterministic); all when count <= 0.
pcl::Indices subsample(const pcl::Indices& points, int count) {
  if (count <= 0 || static_cast<int>(points.size()) <= count) return points;
  pcl::Indices out;
  out.reserve(static_cast<std::size_t>(count));
  const double step = static_cast<double>(points.size()) / count;
  for (int k = 0; k < count; ++k) out.push_back(points[static_cast<std::size_t>(k * step)]);
  return out;
}

// At most `per_region` keypoints in each region: descriptor and matching cost
// then grows with the number of objects, not with their size or the resolution.
pcl::Indices cap_per_region(const pcl::Indices& keypoints, const std::vector<int>& region_of,
                            std::size_t regions, int per_region) {
  std::vector<pcl::Indices> grouped(regions);
  for (int k : keypoints)
    if (region_of[k] >= 0) grouped[region_of[k]].push_back(k);
  pcl::Indices out;
  for (const auto& g : grouped) {
    const auto kept = subsample(g, per_region);
    out.insert(out.end(), kept.begin(), kept.end());
  }
  return out;
}

// Models ordered by how many of the free keypoints match them best (then by the
// mean nearest descriptor distance), the first `count` of them (all when count <= 0).
// No threshold decides here: a model whose descriptors match poorly everywhere
// (colour under other light) is still tried when it is the closest.
std::vector<std::size_t> rank_models(const std::vector<std::size_t>& region_keypoints,
                                     const pcl::Indices& keypoints,
                                     const std::vector<bool>& claimed,
                                     const std::vector<float>& nearest, std::size_t n_models,
                                     int count) {
  std::vector<int> votes(n_models, 0);
  std::vector<double> distance(n_models, 0.0);
  int used = 0;
  for (std::size_t q : region_keypoints) {
    if (claimed[keypoints[q]]) continue;
    const float* d = nearest.data() + q * n_models;
    const std::size_t winner = static_cast<std::size_t>(std::min_element(d, d + n_models) - d);
    if (d[winner] == std::numeric_limits<float>::max()) continue;
    ++votes[winner];
    ++used;
    for (std::size_t m = 0; m < n_models; ++m) distance[m] += d[m];
  }
  std::vector<std::size_t> order(n_models);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return votes[a] != votes[b] ? votes[a] > votes[b] : distance[a] < distance[b];
  });
  if (count > 0 && static_cast<std::size_t>(count) < n_models && used > 0) order.resize(count);
  return order;
}

struct Verdict {
  double support = 0, visible = 0, colour = 1, fitness = 0, rmse = 0, overlap = 0;
  double score = 0;         // fitness weighed by the size prior: ranks hypotheses
  pcl::Indices supporting;  // region points explained by the model
};

Verdict verify(const Cloud& scene, const PointIndex& scene_points, const pcl::Indices& region,
               const std::vector<bool>& claimed, const ModelFeatures& model,
               const Eigen::Matrix4d& model_to_scene, const Eigen::Vector3d& viewpoint,
               const Options& o, std::size_t model_stride = 1) {
  Verdict v;
  const double max2 = o.verify_distance * o.verify_distance;
  const Eigen::Matrix4d scene_to_model = model_to_scene.inverse();
  if (!model_to_scene.allFinite() || !scene_to_model.allFinite()) return v;
  const double scale = std::cbrt(model_to_scene.topLeftCorner<3, 3>().determinant());
  std::vector<float> queries;
  std::vector<int> nn;
  std::vector<float> d2;
  pcl::Indices asked;
  for (int i : region) {
    const Eigen::Vector3f q =
        (scene_to_model * scene[i].getVector3fMap().cast<double>().homogeneous())
            .head<3>()
            .cast<float>();
    if (!q.allFinite()) continue;
    asked.push_back(i);
    queries.insert(queries.end(), {q.x(), q.y(), q.z()});
  }
  model.points.nearest(queries, nn, d2);
  double err_sum = 0;
  Eigen::Vector3d scene_rgb = Eigen::Vector3d::Zero(), model_rgb = Eigen::Vector3d::Zero();
  int claimed_support = 0;
  for (std::size_t c = 0; c < asked.size(); ++c) {
    if (nn[c] < 0) continue;
    const double d2_scene = d2[c] * scale * scale;
    if (d2_scene > max2) continue;
    const int i = asked[c];
    v.supporting.push_back(i);
    err_sum += d2_scene;
    scene_rgb += rgb_of(scene[i]);
    model_rgb += rgb_of((*model.cloud)[nn[c]]);
    claimed_support += claimed[i];
  }
  if (region.empty() || v.supporting.empty()) return v;
  const double n = static_cast<double>(v.supporting.size());
  v.support = n / static_cast<double>(region.size());
  v.rmse = std::sqrt(err_sum / n);
  v.overlap = claimed_support / n;
  // Chromaticity of the supporting points against that of their model partners:
  // shading and exposure change brightness, much less the proportions of r, g, b.
  if (model.coloured && scene_rgb.sum() > 0 && model_rgb.sum() > 0) {
    const double apart = (scene_rgb / scene_rgb.sum() - model_rgb / model_rgb.sum()).norm();
    v.colour = std::max(0.0, 1.0 - apart / o.colour_tolerance);
  }

  // The model's points that face the camera should be seen.
  const Eigen::Matrix3d R = model_to_scene.topLeftCorner<3, 3>() / scale;
  queries.clear();
  for (std::size_t m = 0; m < model.cloud->size(); m += model_stride) {
    const auto& nm = (*model.normals)[m];
    if (!std::isfinite(nm.normal_x)) continue;
    const Eigen::Vector3d w =
        (model_to_scene * (*model.cloud)[m].getVector3fMap().cast<double>().homogeneous())
            .head<3>();
    const Eigen::Vector3d normal = R * nm.getNormalVector3fMap().cast<double>();
    const Eigen::Vector3d to_eye = (viewpoint - w).normalized();
    if (!w.allFinite() || normal.dot(to_eye) < o.visible_min_cos) continue;
    queries.insert(queries.end(), {static_cast<float>(w.x()), static_cast<float>(w.y()),
                                   static_cast<float>(w.z())});
  }
  scene_points.nearest(queries, nn, d2);
  const std::size_t facing = nn.size();
  const auto seen = std::count_if(d2.begin(), d2.end(), [&](float d) { return d <= max2; });
  v.visible = facing ? static_cast<double>(seen) / facing : 0.0;
  const double geometry = std::sqrt(v.support * v.visible);
  v.fitness = (1.0 - o.colour_weight) * geometry + o.colour_weight * v.colour;
  // Models compete by fitness weighed by how usual the measured size is: a
  // shrunken pear explains a lemon as well as a lemon does.
  const double log_scale = std::log(scale);
  v.score =
      o.scale_sigma > 0
          ? v.fitness * std::exp(-log_scale * log_scale / (2.0 * o.scale_sigma * o.scale_sigma))
          : v.fitness;
  return v;
}

}  // namespace

Pipeline::~Pipeline() = default;

std::size_t Pipeline::model_keypoints(std::size_t model) const {
  return features_.at(model)->keypoints.size();
}

Result<std::unique_ptr<Pipeline>> Pipeline::create(const Options& options,
                                                   std::vector<Model> models,
                                                   const std::filesystem::path& cache_dir,
                                                   std::shared_ptr<spdlog::logger> logger) {
  std::unique_ptr<Pipeline> p(new Pipeline());
  p->options_ = options;
  p->log_ = logger ? std::move(logger) : spdlog::default_logger();
  for (const auto& model : models) {
    if (!model.cloud || perception::finite_points(*model.cloud).size() < 10)
      return make_error("model '" + model.id + "' has fewer than 10 finite points");
    std::optional<ModelFeatures> features;
    std::filesystem::path file;
    if (!cache_dir.empty()) {
      file = cache_dir / "localfeatures" / (detail::cache_key(model, options) + ".bin");
      features = detail::read_cache(file);
    }
    if (!features) {
      const auto start = Clock::now();
      features = compute_model(model, options);
      p->log_->debug("model '{}': {} points, {} keypoints ({:.0f} ms)", model.id,
                     features->cloud->size(), features->keypoints.size(), ms_since(start));
      if (!file.empty()) {
        if (auto written = detail::write_cache(file, *features); !written)
          p->log_->warn("cannot cache the features of model '{}': {}", model.id, written.message());
      }
    }
    if (features->keypoints.empty())
      return make_error("model '" + model.id + "' yields no " + to_string(options.descriptor) +
                        " descriptor (too few points for the descriptor radius?)");
    features->points.build(*features->cloud);
    p->features_.push_back(std::make_unique<ModelFeatures>(std::move(*features)));
  }
  p->models_ = std::move(models);
  return p;
}

Result<Output> Pipeline::run(const Cloud& robot_cloud, const Eigen::Vector3d& viewpoint,
                             const CellGeometry& cell) const {
  const Options& o = options_;
  Output out;
  double t_pre = 0, t_normals = 0, t_keypoints = 0, t_descriptors = 0, t_matching = 0,
         t_hypotheses = 0, t_refine = 0, t_verify = 0;
  auto report = [&] {
    out.stage_ms = {{"preprocess", t_pre},      {"normals", t_normals},
                    {"keypoints", t_keypoints}, {"descriptors", t_descriptors},
                    {"matching", t_matching},   {"hypotheses", t_hypotheses},
                    {"refinement", t_refine},   {"verification", t_verify}};
  };

  // --- pre-processing: crop, table plane, clusters, voxels, outliers
  auto scene = std::make_shared<Cloud>();
  std::vector<pcl::Indices> regions;
  {
    StageTimer timer(t_pre);
    perception::Indices points =
        o.crop_to_table
            ? perception::crop(robot_cloud, perception::work_area(cell, o.crop_below, o.crop_above))
            : perception::finite_points(robot_cloud);
    if (o.remove_plane && points.size() >= 3) {
      perception::PlaneOptions plane_options;
      plane_options.distance = o.plane_distance;
      plane_options.max_tilt_deg = o.plane_max_tilt_deg;
      plane_options.seed = o.seed;
      if (auto plane = perception::fit_plane(robot_cloud, points, plane_options)) {
        if (plane->signed_distance(viewpoint) < 0) plane->coefficients = -plane->coefficients;
        points = perception::above_plane(robot_cloud, points, *plane, o.min_height,
                                         std::numeric_limits<double>::max());
      } else {
        log_->debug("no table plane: {}", plane.message());
      }
    }
    log_->debug("{} points over the table", points.size());
    perception::Clusters clusters;
    if (o.cluster_tolerance > 0) {
      perception::ClusterOptions cluster_options;
      cluster_options.tolerance = o.cluster_tolerance;
      cluster_options.min_size = o.cluster_min_points;
      cluster_options.max_size = o.cluster_max_points;
      clusters = perception::cluster(robot_cloud, points, cluster_options);
    } else if (static_cast<int>(points.size()) >= o.cluster_min_points) {
      clusters.push_back(std::move(points));
    }
    for (const auto& c : clusters) {
      auto voxels = perception::voxel_grid(robot_cloud, c, o.voxel);
      perception::Indices keep = perception::finite_points(*voxels);
      if (o.outlier_k > 0 && static_cast<int>(keep.size()) > o.outlier_k)
        keep = perception::remove_outliers(*voxels, keep, o.outlier_k, o.outlier_stddev);
      if (keep.size() < 10) continue;
      pcl::Indices region;
      for (int i : keep) {
        region.push_back(static_cast<int>(scene->size()));
        scene->push_back((*voxels)[i]);
      }
      regions.push_back(std::move(region));
    }
  }
  if (scene->empty()) {
    report();
    return out;
  }

  // --- features of the scene
  detail::Normals::Ptr normals;
  {
    StageTimer timer(t_normals);
    normals = detail::estimate_normals(*scene, o.normal_radius, viewpoint.cast<float>(), false,
                                       o.threads);
  }
  std::vector<int> region_of(scene->size(), -1);
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (int i : regions[r]) region_of[i] = static_cast<int>(r);
  pcl::Indices keypoints;
  {
    StageTimer timer(t_keypoints);
    keypoints = cap_per_region(detail::detect_keypoints(*scene, *normals, regions, o), region_of,
                               regions.size(), o.max_region_keypoints);
  }
  detail::Descriptors descriptors;
  {
    StageTimer timer(t_descriptors);
    descriptors = detail::describe(*scene, *normals, keypoints, o);
  }
  log_->debug("{} regions, {} points, {} keypoints with descriptors", regions.size(), scene->size(),
              keypoints.size());

  // --- matching: correspondences per region and model, and each keypoint's best model
  const std::size_t n_models = features_.size();
  std::vector<std::vector<std::vector<Correspondence>>> corrs(
      regions.size(), std::vector<std::vector<Correspondence>>(n_models));
  std::vector<float> nearest(keypoints.size() * n_models, std::numeric_limits<float>::max());
  if (descriptors.rows() > 0) {
    // Exact nearest neighbours, one matrix product per model: descriptors are unit
    // vectors, so |q - m|^2 = 2 - 2 q.m. (FLANN's randomised trees shuffle with
    // std::random_device: their approximate answers changed from run to run.)
    StageTimer timer(t_matching);
    const auto query = descriptor_matrix(descriptors);
    for (std::size_t m = 0; m < n_models; ++m) {
      const ModelFeatures& model = *features_[m];
      const Eigen::MatrixXf dots = query * descriptor_matrix(model.descriptors).transpose();
      const int kk = std::min<int>(o.match_neighbours, static_cast<int>(dots.cols()));
      std::vector<std::pair<float, int>> best;  // (squared distance, model row), nearest first
      for (Eigen::Index q = 0; q < dots.rows(); ++q) {
        best.clear();
        for (Eigen::Index j = 0; j < dots.cols(); ++j) {
          const float d2 = std::max(0.0f, 2.0f - 2.0f * dots(q, j));
          if (static_cast<int>(best.size()) == kk && d2 >= best.back().first) continue;
          if (static_cast<int>(best.size()) == kk) best.pop_back();
          best.insert(
              std::upper_bound(best.begin(), best.end(), std::pair{d2, static_cast<int>(j)}),
              {d2, static_cast<int>(j)});
        }
        if (!best.empty()) nearest[q * n_models + m] = best.front().first;
        for (const auto& [d2, j] : best) {
          if (d2 > o.match_distance) continue;
          const int r = region_of[keypoints[q]];
          corrs[r][m].push_back({keypoints[q], model.keypoints[j]});
        }
      }
    }
  }
  std::vector<std::vector<std::size_t>> keypoints_of(regions.size());
  for (std::size_t q = 0; q < keypoints.size(); ++q)
    keypoints_of[region_of[keypoints[q]]].push_back(q);

  // --- hypotheses, refinement, verification, per region. Every hypothesis is
  // refined and scored coarsely on a subsample; the best few are refined on all
  // points and verified: cost per region is bounded by candidate_models x hypotheses.
  PointIndex scene_points;
  scene_points.build(*scene);
  std::vector<bool> claimed(scene->size(), false);
  Options coarse = o;
  coarse.icp_iterations = o.coarse_iterations;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const pcl::Indices& region = regions[r];
    const pcl::Indices region_sample = subsample(region, o.coarse_points);
    bool found = false;
    for (int instance = 0; instance < o.max_instances; ++instance) {
      pcl::Indices free;
      for (int i : region)
        if (!claimed[i]) free.push_back(i);
      if (static_cast<int>(free.size()) < std::max(10, o.min_instance_points)) break;
      const pcl::Indices free_sample = subsample(free, o.coarse_points);
      std::vector<std::size_t> candidates;
      {
        StageTimer timer(t_matching);
        candidates =
            rank_models(keypoints_of[r], keypoints, claimed, nearest, n_models, o.candidate_models);
      }
      struct Candidate {
        std::size_t model;
        Eigen::Matrix4d T;
        Verdict verdict;
      };
      std::vector<Candidate> rough;
      for (std::size_t m : candidates) {
        const ModelFeatures& model = *features_[m];
        std::vector<Correspondence> usable;
        for (const auto& c : corrs[r][m])
          if (!claimed[c.scene]) usable.push_back(c);
        std::vector<Hypothesis> hypotheses;
        {
          StageTimer timer(t_hypotheses);
          const std::uint32_t seed = o.seed + 7919u * static_cast<std::uint32_t>(r) +
                                     104729u * static_cast<std::uint32_t>(m) +
                                     15485863u * static_cast<std::uint32_t>(instance);
          if (static_cast<int>(usable.size()) >= std::max(3, o.min_correspondences))
            hypotheses = ransac(usable, *scene, *model.cloud, o, seed);
          if (o.upright_hypotheses > 0) {
            auto upright = upright_poses(*scene, free, *model.cloud, viewpoint, o);
            hypotheses.insert(hypotheses.end(), upright.begin(), upright.end());
          }
        }
        log_->debug("region {} ({} free points) model '{}': {} correspondences, {} hypotheses", r,
                    free.size(), models_[m].id, usable.size(), hypotheses.size());
        const std::size_t model_stride =
            std::max<std::size_t>(1, model.cloud->size() / std::max(1, 2 * o.coarse_points));
        for (const Hypothesis& h : hypotheses) {
          Eigen::Matrix4d T;
          {
            StageTimer timer(t_refine);
            T = refine(*scene, free_sample, model, h.T, coarse);
          }
          StageTimer timer(t_verify);
          rough.push_back({m, T,
                           verify(*scene, scene_points, region_sample, claimed, model, T, viewpoint,
                                  o, model_stride)});
        }
      }
      for (const auto& c : rough)
        log_->trace(
            "region {} coarse '{}': support {:.2f}, visible {:.2f}, colour {:.2f}, score {:.2f}, "
            "scale {:.2f}",
            r, models_[c.model].id, c.verdict.support, c.verdict.visible, c.verdict.colour,
            c.verdict.score, std::cbrt(c.T.topLeftCorner<3, 3>().determinant()));
      std::stable_sort(rough.begin(), rough.end(), [](const Candidate& a, const Candidate& b) {
        return a.verdict.score > b.verdict.score;
      });
      if (static_cast<int>(rough.size()) > o.refine_best) rough.resize(o.refine_best);
      std::optional<Candidate> best;
      for (const Candidate& c : rough) {
        const ModelFeatures& model = *features_[c.model];
        Eigen::Matrix4d T;
        {
          StageTimer timer(t_refine);
          T = refine(*scene, free, model, c.T, o);
        }
        StageTimer timer(t_verify);
        Verdict v = verify(*scene, scene_points, region, claimed, model, T, viewpoint, o);
        log_->debug(
            "region {} model '{}': support {:.2f}, visible {:.2f}, colour {:.2f}, "
            "fitness {:.2f}, score {:.2f} (coarse {:.2f}), overlap {:.2f}",
            r, models_[c.model].id, v.support, v.visible, v.colour, v.fitness, v.score,
            c.verdict.score, v.overlap);
        if (v.visible < o.min_visible || v.fitness < o.min_fitness || v.overlap > o.max_overlap)
          continue;
        // Support is judged on the points still free, so a second instance counts.
        const double free_support =
            (v.support * static_cast<double>(region.size()) * (1.0 - v.overlap)) /
            static_cast<double>(free.size());
        if (free_support < o.min_support) continue;
        if (!best || v.score > best->verdict.score) best = Candidate{c.model, T, std::move(v)};
      }
      if (!best) break;
      Detection d;
      d.model = best->model;
      const Eigen::Matrix3d A = best->T.topLeftCorner<3, 3>();
      d.scale = std::cbrt(A.determinant());
      d.pose.linear() = A / d.scale;
      d.pose.translation() = best->T.topRightCorner<3, 1>();
      d.fitness = best->verdict.fitness;
      d.support = best->verdict.support;
      d.visible = best->verdict.visible;
      d.rmse = best->verdict.rmse;
      d.colour = best->verdict.colour;
      d.support_points = std::make_shared<Cloud>();
      for (int i : best->verdict.supporting) {
        d.mean_rgb += rgb_of((*scene)[i]);
        d.support_points->push_back((*scene)[i]);
        claimed[i] = true;
      }
      d.mean_rgb /= static_cast<double>(best->verdict.supporting.size());
      out.detections.push_back(std::move(d));
      found = true;
    }
    // A region no model explains is an object of no known kind.
    if (!found) {
      auto unknown = std::make_shared<Cloud>();
      for (int i : region) unknown->push_back((*scene)[i]);
      out.unmatched.push_back(std::move(unknown));
    }
  }
  report();
  return out;
}

}  // namespace sortcell::localfeatures
