#include "sortcell/perception/preprocess.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/conditional_euclidean_clustering.h>
#include <pcl/segmentation/extract_clusters.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace sortcell::perception {
namespace {

bool finite(const pcl::PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

Eigen::Vector3d pos(const pcl::PointXYZRGBA& p) { return {p.x, p.y, p.z}; }

pcl::IndicesPtr share(const Indices& indices) { return std::make_shared<Indices>(indices); }

// A non-owning pointer for PCL's filters, which want shared pointers: no copy of
// a 640x480 frame per call. Valid while `cloud` is.
Cloud::ConstPtr borrow(const Cloud& cloud) {
  return {&cloud, [](const Cloud*) {}};
}

// Least-squares plane through the points (smallest eigenvector of the covariance).
Eigen::Vector4d fit_least_squares(const std::vector<Eigen::Vector3d>& points,
                                  const Eigen::Vector3d& axis) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  // The six sums by hand: Eigen's d * d^T here went through the stack (a store-to-load
  // stall per point) and took most of the plane fit's time.
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z();
    yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
  }
  Eigen::Matrix3d cov;
  cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.dot(axis) < 0) n = -n;
  return {n.x(), n.y(), n.z(), -n.dot(mean)};
}

}  // namespace

WorkArea work_area(const CellGeometry& cell, double below, double above) {
  WorkArea area;
  area.min = cell.table_min;
  area.max = cell.table_max;
  area.min.z() = std::min(cell.table_min.z(), cell.table_max.z()) - below;
  area.max.z() = std::max(cell.table_min.z(), cell.table_max.z()) + above;
  return area;
}

Cloud::Ptr to_robot_frame(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera) {
  auto out = std::make_shared<Cloud>();
  to_robot_frame(camera_cloud, T_robot_camera, *out);
  return out;
}

namespace {
// The organisation and header of the camera cloud, the sensor pose of the robot frame.
void take_layout(const Cloud& camera_cloud, Cloud& out) {
  out.width = camera_cloud.width;
  out.height = camera_cloud.height;
  out.is_dense = camera_cloud.is_dense;
  out.header = camera_cloud.header;
  out.sensor_origin_ = Eigen::Vector4f::Zero();
  out.sensor_orientation_ = Eigen::Quaternionf::Identity();
}
}  // namespace

void to_robot_frame(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera,
                    Cloud& out) {
  const Eigen::Isometry3f T = T_robot_camera.cast<float>();
  out.points.resize(camera_cloud.size());
  for (std::size_t i = 0; i < camera_cloud.size(); ++i) {
    auto p = camera_cloud[i];
    if (finite(p)) p.getVector3fMap() = T * p.getVector3fMap();
    out.points[i] = p;
  }
  take_layout(camera_cloud, out);
}

void to_robot_frame_and_crop(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera,
                             const WorkArea& area, CroppedFrame& frame) {
  const Eigen::Isometry3f T = T_robot_camera.cast<float>();
  const Eigen::Vector3f lo = area.min.cast<float>(), hi = area.max.cast<float>();
  Cloud& out = frame.cloud;
  pcl::PointXYZRGBA nan_point;
  nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN();
  if (out.size() != camera_cloud.size()) {
    out.points.assign(camera_cloud.size(), nan_point);
    frame.inside.clear();  // nothing to reset
  }
  frame.before.swap(frame.inside);
  frame.inside.clear();
  frame.positions.clear();
  const Eigen::Matrix3f R = T.linear();
  const Eigen::Vector3f t = T.translation();
  // The loop reads only locals, which its stores cannot alias: through the clouds'
  // members, the data pointers and size were reloaded for every point (a D scene's frame
  // in cache took 1.25 ms instead of 0.76; a frame fresh from memory gains little).
  const pcl::PointXYZRGBA* in = camera_cloud.points.data();
  pcl::PointXYZRGBA* kept = out.points.data();
  const std::size_t size = camera_cloud.size();
  // One robot coordinate at a time, each tested before the next is computed: most
  // points outside the area fail the first test. Same arithmetic, in the same
  // order, as T * p. NaN fails every test.
  auto coordinate = [&R, &t](int k, const pcl::PointXYZRGBA& c) {
    return R(k, 0) * c.x + R(k, 1) * c.y + R(k, 2) * c.z + t[k];
  };
  for (std::size_t i = 0; i < size; ++i) {
    const auto& c = in[i];
    const float z = coordinate(2, c);
    if (!(z >= lo.z() && z <= hi.z())) continue;
    const float x = coordinate(0, c);
    if (!(x >= lo.x() && x <= hi.x())) continue;
    const float y = coordinate(1, c);
    if (!(y >= lo.y() && y <= hi.y())) continue;
    auto& p = kept[i];
    p = c;
    p.x = x, p.y = y, p.z = z;
    frame.inside.push_back(static_cast<int>(i));
    frame.positions.emplace_back(x, y, z);
  }
  // The points inside the last frame but not this one become NaN again (both ascend).
  auto now = frame.inside.begin();
  for (int i : frame.before) {
    while (now != frame.inside.end() && *now < i) ++now;
    if (now == frame.inside.end() || *now != i) out.points[i] = nan_point;
  }
  take_layout(camera_cloud, out);
  out.is_dense = false;
}

Indices finite_points(const Cloud& cloud) {
  Indices out;
  out.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i])) out.push_back(static_cast<int>(i));
  return out;
}

Indices crop(const Cloud& cloud, const WorkArea& area) {
  const Eigen::Vector3f lo = area.min.cast<float>(), hi = area.max.cast<float>();
  Indices out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!finite(p)) continue;
    if (p.x >= lo.x() && p.x <= hi.x() && p.y >= lo.y() && p.y <= hi.y() && p.z >= lo.z() &&
        p.z <= hi.z())
      out.push_back(static_cast<int>(i));
  }
  return out;
}

Result<Plane> fit_plane(const Cloud& cloud, const Indices& indices, const PlaneOptions& options) {
  Positions points;
  points.reserve(indices.size());
  for (int i : indices) points.push_back(cloud[i].getVector3fMap());
  return fit_plane(points, options);
}

Result<Plane> fit_plane(const Positions& points, const PlaneOptions& options) {
  if (points.size() < 3) return make_error("too few points to fit a table plane");
  // Hypotheses are scored on at most 4000 points drawn at random (with
  // replacement), the winner refined and checked on at most ~20000 evenly spread
  // ones (more do not move a plane measurably); both gathered once, as doubles.
  std::mt19937 rng(options.seed);
  std::vector<Eigen::Vector3d> sample;
  if (points.size() > 4000) {
    std::uniform_int_distribution<std::size_t> any(0, points.size() - 1);
    sample.resize(4000);
    for (auto& p : sample) p = points[any(rng)].cast<double>();
  } else {
    for (const auto& p : points) sample.push_back(p.cast<double>());
  }
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 20000);
  std::vector<Eigen::Vector3d> spread;
  spread.reserve(points.size() / stride + 1);
  for (std::size_t k = 0; k < points.size(); k += stride)
    spread.push_back(points[k].cast<double>());
  const Eigen::Vector3d axis = options.axis.normalized();
  const double cos_tilt = std::cos(options.max_tilt_deg * M_PI / 180.0);
  std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
  Eigen::Vector4d best(0, 0, 1, 0);
  std::size_t best_count = 0;
  // Adaptive RANSAC: with inlier fraction w, one draw is all inliers with probability
  // w^3, so log(1 - p) / log(1 - w^3) draws find such a triple with probability p.
  double needed = options.max_iterations;
  for (int it = 0; it < options.max_iterations && it < needed; ++it) {
    const Eigen::Vector3d& a = sample[pick(rng)];
    const Eigen::Vector3d& b = sample[pick(rng)];
    const Eigen::Vector3d& c = sample[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.dot(axis) < 0) n = -n;
    if (options.max_tilt_deg > 0 && n.dot(axis) < cos_tilt) continue;
    const double d = -n.dot(a);
    std::size_t count = 0;
    for (const auto& p : sample)
      if (std::abs(n.dot(p) + d) <= options.distance) ++count;
    if (count > best_count) {
      best_count = count;
      best << n, d;
      const double w = static_cast<double>(count) / sample.size();
      const double p = std::clamp(options.success_probability, 0.0, 1.0);
      if (p < 1.0 && w > 0.0)
        needed = w >= 1.0 ? 1.0 : std::log(1.0 - p) / std::log(1.0 - w * w * w);
    }
  }
  if (best_count < 3) return make_error("no table plane found");
  Plane plane;
  plane.coefficients = best;
  auto support = [&] {
    std::vector<Eigen::Vector3d> in;
    for (const auto& p : spread)
      if (std::abs(plane.signed_distance(p)) <= options.distance) in.push_back(p);
    return in;
  };
  for (int round = 0; round < 2; ++round) {  // least squares on the inliers, twice
    const auto in = support();
    if (in.size() < 3) break;
    plane.coefficients = fit_least_squares(in, axis);
  }
  plane.inlier_fraction = static_cast<double>(support().size()) / spread.size();
  if (plane.inlier_fraction < options.min_inlier_fraction)
    return make_error("no table plane found (best plane holds " +
                      std::to_string(static_cast<int>(100 * plane.inlier_fraction)) +
                      " % of the points)");
  return plane;
}

Indices above_plane(const Cloud& cloud, const Indices& indices, const Plane& plane,
                    double min_height, double max_height) {
  Indices out;
  for (int i : indices) {
    const double h = plane.signed_distance(pos(cloud[i]));
    if (h > min_height && h <= max_height) out.push_back(i);
  }
  return out;
}

Indices above_plane(const CroppedFrame& frame, const Plane& plane, double min_height,
                    double max_height) {
  Indices out;
  for (std::size_t k = 0; k < frame.inside.size(); ++k) {
    const double h = plane.signed_distance(frame.positions[k].cast<double>());
    if (h > min_height && h <= max_height) out.push_back(frame.inside[k]);
  }
  return out;
}

Cloud::Ptr voxel_grid(const Cloud& cloud, const Indices& indices, double leaf) {
  pcl::VoxelGrid<pcl::PointXYZRGBA> grid;
  grid.setInputCloud(borrow(cloud));
  grid.setIndices(share(indices));
  const float l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.setDownsampleAllData(true);
  auto out = std::make_shared<Cloud>();
  grid.filter(*out);
  return out;
}

Indices remove_outliers(const Cloud& cloud, const Indices& indices, int mean_k, double stddev_mul) {
  if (static_cast<int>(indices.size()) <= mean_k) return indices;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZRGBA> sor;
  sor.setInputCloud(borrow(cloud));
  sor.setIndices(share(indices));
  sor.setMeanK(mean_k);
  sor.setStddevMulThresh(stddev_mul);
  Indices out;
  sor.filter(out);
  return out;
}

double chromaticity_distance(const pcl::PointXYZRGBA& a, const pcl::PointXYZRGBA& b) {
  const Eigen::Vector3f ca = Eigen::Vector3i(a.r, a.g, a.b).cast<float>();
  const Eigen::Vector3f cb = Eigen::Vector3i(b.r, b.g, b.b).cast<float>();
  // +1 keeps black finite; it is far from every colour but black anyway.
  return (ca / (1.f + ca.sum()) - cb / (1.f + cb.sum())).norm();
}

Indices mixed_outline(const Cloud& image, const Indices& cluster,
                      const MixedOutlineOptions& options) {
  Indices mixed;
  if (image.height <= 1 || cluster.empty()) return mixed;
  const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
  constexpr int kInside = 3, kBeyond = 2;  // pixels: past a ring or two of mixed ones
  const auto contrast = static_cast<float>(options.min_contrast);
  const auto step = static_cast<float>(options.min_step);
  struct Pixel {
    int index, u, v;
  };
  std::vector<Pixel> remaining;
  remaining.reserve(cluster.size());
  // Membership on the cluster's bounding box of the image grid.
  int u0 = w, u1 = -1, v0 = h, v1 = -1;
  for (int i : cluster) {
    const Pixel q{i, i % w, i / w};
    remaining.push_back(q);
    u0 = std::min(u0, q.u), u1 = std::max(u1, q.u), v0 = std::min(v0, q.v), v1 = std::max(v1, q.v);
  }
  const int bw = u1 - u0 + 1;
  std::vector<char> in(static_cast<std::size_t>(bw) * (v1 - v0 + 1), 0);
  auto slot = [&](int u, int v) -> char& {
    return in[static_cast<std::size_t>(v - v0) * bw + (u - u0)];
  };
  auto member = [&](int u, int v) {
    return u >= u0 && u <= u1 && v >= v0 && v <= v1 && slot(u, v);
  };
  for (const Pixel& q : remaining) slot(q.u, q.v) = 1;
  auto rgb = [&](const pcl::PointXYZRGBA& p) { return Eigen::Vector3f(p.r, p.g, p.b); };
  for (int ring = 0; ring < options.rings; ++ring) {
    std::vector<Pixel> kept;
    const std::size_t before = mixed.size();
    for (const Pixel& q : remaining) {
      bool is_mixed = false;
      for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        if (member(q.u + du, q.v + dv)) continue;  // not the outline this way
        const int uo = q.u + kBeyond * du, vo = q.v + kBeyond * dv;
        const int ui = q.u - kInside * du, vi = q.v - kInside * dv;
        if (uo < 0 || uo >= w || vo < 0 || vo >= h || !member(ui, vi)) continue;
        const auto& p = image[static_cast<std::size_t>(q.index)];
        const auto& a = image.at(ui, vi);
        const auto& b = image.at(uo, vo);
        // Beyond must be a surface behind (NaN fails: a pixel without a return may have
        // no colour either), and of another colour than the inside.
        if (!(b.z > p.z + step) || (rgb(a) - rgb(b)).norm() < contrast) continue;
        // A bled pixel shows the surface behind as it is, not a blend: at most half as far
        // from its colour as from the inside's (a rim shaded darker, or blended over a
        // pixel's width, lies between the two).
        if ((rgb(p) - rgb(b)).norm() < 0.5f * (rgb(p) - rgb(a)).norm() &&
            chromaticity_distance(p, b) < 0.5 * chromaticity_distance(p, a)) {
          is_mixed = true;
          break;
        }
      }
      if (is_mixed)
        mixed.push_back(q.index);
      else
        kept.push_back(q);
    }
    if (mixed.size() == before) break;
    // Taken out after the ring, so that each ring is judged on the outline as it was.
    for (std::size_t k = before; k < mixed.size(); ++k) slot(mixed[k] % w, mixed[k] / w) = 0;
    remaining.swap(kept);
  }
  return mixed;
}

Clusters organised_clusters(const Cloud& organised, const Indices& indices,
                            const ClusterOptions& options) {
  const int w = static_cast<int>(organised.width), h = static_cast<int>(organised.height);
  const int n = w * h;
  // Union-find over the selected pixels.
  std::vector<int> parent(n, -1);
  for (int i : indices) parent[i] = i;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const float fixed2 = static_cast<float>(options.tolerance * options.tolerance);
  const Eigen::Vector3f viewpoint = options.viewpoint.cast<float>();
  const auto range_tolerance = static_cast<float>(options.range_tolerance);
  const int r = std::max(1, options.pixel_radius);
  const bool by_colour = options.chromaticity_tolerance > 0;
  for (int i : indices) {
    const int u = i % w, v = i / w;
    const auto& p = organised[i];
    const float range_gap = range_tolerance * (p.getVector3fMap() - viewpoint).squaredNorm();
    const float tol2 = std::max(fixed2, range_gap * range_gap);
    // Forward half of the neighbourhood only: each pair is visited once.
    for (int dv = 0; dv <= r; ++dv) {
      if (v + dv >= h) break;
      for (int du = -r; du <= r; ++du) {
        if (dv == 0 && du <= 0) continue;
        const int uu = u + du;
        if (uu < 0 || uu >= w) continue;
        const int j = (v + dv) * w + uu;
        if (parent[j] < 0) continue;
        if ((organised[j].getVector3fMap() - p.getVector3fMap()).squaredNorm() > tol2) continue;
        if (by_colour && chromaticity_distance(organised[j], p) > options.chromaticity_tolerance)
          continue;
        const int a = find(i), b = find(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  // Every root found first; then a root's own slot holds its cluster as -2 - number
  // (no second frame-sized array).
  std::vector<int> root_of(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) root_of[k] = find(indices[k]);
  Clusters clusters;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    int& mark = parent[root_of[k]];
    if (mark >= 0) {
      mark = -2 - static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[-2 - mark].push_back(indices[k]);
  }
  std::erase_if(clusters, [&](const Indices& c) {
    return static_cast<int>(c.size()) < options.min_size ||
           static_cast<int>(c.size()) > options.max_size;
  });
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Indices& a, const Indices& b) { return a.size() > b.size(); });
  return clusters;
}

Clusters euclidean_clusters(const Cloud& cloud, const Indices& indices,
                            const ClusterOptions& options) {
  if (indices.empty()) return {};
  auto input = borrow(cloud);
  std::vector<pcl::PointIndices> found;
  // The two PCL classes share these setters, not a base class that has them.
  auto configure = [&](auto& clustering) {
    clustering.setClusterTolerance(options.tolerance);  // a float for the conditional one
    clustering.setMinClusterSize(options.min_size);
    clustering.setMaxClusterSize(options.max_size);
    clustering.setInputCloud(input);
    clustering.setIndices(share(indices));
  };
  if (options.chromaticity_tolerance > 0) {
    pcl::ConditionalEuclideanClustering<pcl::PointXYZRGBA> cec;
    configure(cec);
    const double tol = options.chromaticity_tolerance;
    cec.setConditionFunction([tol](const pcl::PointXYZRGBA& a, const pcl::PointXYZRGBA& b, float) {
      return chromaticity_distance(a, b) <= tol;
    });
    cec.segment(found);
  } else {
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZRGBA>>();
    tree->setInputCloud(input, share(indices));
    pcl::EuclideanClusterExtraction<pcl::PointXYZRGBA> ece;
    configure(ece);
    ece.setSearchMethod(tree);
    ece.extract(found);
  }
  Clusters clusters;
  for (auto& c : found) clusters.push_back(std::move(c.indices));
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Indices& a, const Indices& b) { return a.size() > b.size(); });
  return clusters;
}

Clusters cluster(const Cloud& cloud, const Indices& indices, const ClusterOptions& options) {
  if (cloud.height > 1 && cloud.width * cloud.height == cloud.size())
    return organised_clusters(cloud, indices, options);
  return euclidean_clusters(cloud, indices, options);
}

Cloud::Ptr extract(const Cloud& cloud, const Indices& indices) {
  auto out = std::make_shared<Cloud>();
  out->reserve(indices.size());
  for (int i : indices) out->push_back(cloud[i]);
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  out->is_dense = false;
  return out;
}

}  // namespace sortcell::perception
