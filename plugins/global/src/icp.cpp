#include "icp.hpp"

#include <pcl/features/normal_3d.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

#include "nearest_grid.hpp"
#include "sortcell/perception/point_index.hpp"
#include "sortcell/scene/cache_file.hpp"

namespace sortcell::global {

namespace {

// The grid's cells and how far from the surface they are listed (model frame, m): most
// correspondence searches lie within a few millimetres of it (D: 5 mm saved 1.3 ms of
// CPU per scene, 8 mm 2 ms at 6.6 MB for the fruit library, 12 mm no more at 8.4 MB).
constexpr float kGridCell = 0.002f;
constexpr float kGridBand = 0.008f;
// A coarser grid answers most of the first, wider-reaching ICP iterations' searches
// beyond that band, and tells which lie too far for any correspondence (D: 0.4 ms of
// CPU less per scene; 2.4 MB more for the fruit library; 30 ms more per model's first fit).
constexpr float kCoarseCell = 0.006f;
constexpr float kCoarseBand = 0.020f;
constexpr std::uint32_t kGridFormat = 2;  // of the grids' cache files

// Columns of 3D points (the first n correspondences, taken without a copy).
using Points = Eigen::Ref<const Eigen::Matrix3Xd>;

// The rotation about `axis` (unit) and translation that best map a onto b (least
// squares): the angle of the correlation of the centred points in the plane normal to it.
Eigen::Matrix4d align_about_axis(const Points& a, const Points& b, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d ma = a.rowwise().mean(), mb = b.rowwise().mean();
  double sin_sum = 0, cos_sum = 0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    Eigen::Vector3d p = a.col(i) - ma, q = b.col(i) - mb;
    p -= axis.dot(p) * axis, q -= axis.dot(q) * axis;
    sin_sum += axis.dot(p.cross(q));
    cos_sum += p.dot(q);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), axis).toRotationMatrix();
  T.translation() = mb - T.linear() * ma;
  return T.matrix();
}

// One Gauss-Newton step of the point-to-plane metric: the small motion (rotation
// about a's centroid, then translation) that minimises sum (normal_i . (a_i' - b_i))^2.
// K unknowns: 6 (free rotation), 4 (rotation about `axis` only) or 3 (none); the
// first K - 3 are the rotation. Slightly damped: about a sphere's centre the rotation
// is unobservable and stays put.
template <int K>
Eigen::Matrix4d point_to_plane_step(const Points& a, const Points& b, const Points& normals,
                                    const Eigen::Vector3d& axis) {
  const Eigen::Vector3d centre = a.rowwise().mean();
  Eigen::Matrix<double, K, K> H = Eigen::Matrix<double, K, K>::Zero();
  Eigen::Matrix<double, K, 1> g = Eigen::Matrix<double, K, 1>::Zero(), J;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const Eigen::Vector3d normal = normals.col(i), turn = (a.col(i) - centre).cross(normal);
    if constexpr (K == 6) J << turn, normal;
    if constexpr (K == 4) J << turn.dot(axis), normal;
    if constexpr (K == 3) J = normal;
    H.noalias() += J * J.transpose();
    g.noalias() += J * normal.dot(a.col(i) - b.col(i));
  }
  H.diagonal().array() += 1e-6 * H.trace() / K + 1e-12;
  const Eigen::Matrix<double, K, 1> x = H.ldlt().solve(-g);
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  if constexpr (K == 6) omega = x.template head<3>();
  if constexpr (K == 4) omega = x[0] * axis;
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  if (omega.norm() > 0)
    step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  step.translation() = centre - step.linear() * centre + x.template tail<3>();
  return step.matrix();
}

// Unit normals of the model's surface at its points (PCL, 12 nearest neighbours);
// zero where the neighbourhood is degenerate, so such a point adds nothing.
std::vector<Eigen::Vector3f> surface_normals(const Cloud::ConstPtr& model) {
  pcl::NormalEstimation<pcl::PointXYZRGBA, pcl::Normal> estimation;
  estimation.setInputCloud(model);
  estimation.setKSearch(12);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  std::vector<Eigen::Vector3f> out(normals.size(), Eigen::Vector3f::Zero());
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].getNormalVector3fMap().allFinite())
      out[i] = normals[i].getNormalVector3fMap().normalized();
  return out;
}

// with_underside: a mirrored point this near a model point adds nothing (m).
constexpr float kUndersideGap = 0.003f;

}  // namespace

Cloud::ConstPtr with_underside(const Cloud& model, double bottom) {
  auto out = std::make_shared<Cloud>(model);
  float high = -std::numeric_limits<float>::infinity();
  for (const auto& p : model)
    if (std::isfinite(p.z)) high = std::max(high, p.z);
  if (!std::isfinite(bottom) || !(high > bottom)) return out;
  const auto middle = static_cast<float>(0.5 * (bottom + high));
  std::vector<float> queries;
  std::vector<Cloud::PointType> mirrored;
  for (auto p : model) {
    if (!std::isfinite(p.z) || p.z <= middle) continue;
    p.z = 2 * middle - p.z;
    mirrored.push_back(p);
    queries.insert(queries.end(), {p.x, p.y, p.z});
  }
  perception::PointIndex index(model);
  std::vector<int> nearest;
  std::vector<float> d2;
  index.nearest(queries, nearest, d2, kUndersideGap * kUndersideGap);
  for (std::size_t k = 0; k < mirrored.size(); ++k)
    if (nearest[k] < 0) out->push_back(mirrored[k]);
  out->width = static_cast<std::uint32_t>(out->size()), out->height = 1;
  return out;
}

struct ModelAligner::Impl {
  Cloud::ConstPtr model;
  std::filesystem::path cache_dir;  // empty: the grids are not kept
  perception::PointIndex index;     // for the queries the grid does not cover
  // Built on the model's first fit, not at start-up (about 105 ms a fruit model), or read
  // from `cache_dir` when an earlier run kept them: start-up stays short, and models that
  // never appear cost nothing.
  mutable std::once_flag grid_built;
  mutable NearestGrid grid, coarse;
  void build_grids() const;
  // Built on the first point-to-plane fit, like the grid (20-80 ms a fruit model).
  mutable std::once_flag normals_built;
  mutable std::vector<Eigen::Vector3f> normals;

  // PointIndex::nearest, the grids first.
  void nearest(std::vector<float>& queries, std::vector<int>& nn, std::vector<float>& d2,
               float max_d2 = std::numeric_limits<float>::infinity()) const;
};

void ModelAligner::Impl::nearest(std::vector<float>& queries, std::vector<int>& nn,
                                 std::vector<float>& d2, float max_d2) const {
  std::call_once(grid_built, [this] { build_grids(); });
  const std::size_t n = queries.size() / 3;
  nn.resize(n), d2.resize(n);
  const float miss = std::max(grid.miss_distance(), coarse.miss_distance()), miss2 = miss * miss;
  std::vector<float> rest;
  std::vector<std::size_t> at;
  grid.nearest(queries.data(), n, nn.data(), d2.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (nn[i] >= 0) continue;
    nn[i] = coarse.nearest(&queries[3 * i], d2[i]);
    if (nn[i] >= 0) continue;
    // Farther than the bound from every point: the tree would find none either.
    if (max_d2 < miss2) {
      d2[i] = std::numeric_limits<float>::max();
      continue;
    }
    rest.insert(rest.end(), {queries[3 * i], queries[3 * i + 1], queries[3 * i + 2]});
    at.push_back(i);
  }
  if (at.empty()) return;
  std::vector<int> rest_nn;
  std::vector<float> rest_d2;
  index.nearest(rest, rest_nn, rest_d2, max_d2);
  for (std::size_t k = 0; k < at.size(); ++k) nn[at[k]] = rest_nn[k], d2[at[k]] = rest_d2[k];
}

void ModelAligner::Impl::build_grids() const {
  scene::cache::Hasher key;
  key.value(kGridFormat);
  for (float v : {kGridCell, kGridBand, kCoarseCell, kCoarseBand}) key.value(v);
  key.value(model->size());
  for (const auto& p : *model) key.value(p.x), key.value(p.y), key.value(p.z);
  std::ostringstream name;
  name << "grids-" << std::hex << key.h << ".bin";
  const std::filesystem::path file =
      cache_dir.empty() ? std::filesystem::path() : cache_dir / "global" / name.str();
  // The file: the key, a checksum of the rest, the two grids.
  const auto checksum = [](const std::string& bytes) {
    scene::cache::Hasher sum;
    sum.bytes(bytes.data(), bytes.size());
    return sum.h;
  };
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    std::uint64_t stored = 0, sum = 0;
    if (in && scene::cache::get(in, stored) && stored == key.h && scene::cache::get(in, sum)) {
      std::istringstream grids(std::string(std::istreambuf_iterator<char>(in), {}));
      if (sum == checksum(grids.str()) && grid.load(grids, model->size()) &&
          coarse.load(grids, model->size()))
        return;
    }
  }
  grid = NearestGrid(*model, kGridCell, kGridBand);
  coarse = NearestGrid(*model, kCoarseCell, kCoarseBand);
  if (file.empty()) return;
  std::ostringstream grids;
  grid.save(grids);
  coarse.save(grids);
  const std::string bytes = grids.str();
  scene::cache::write_file(file, [&](std::ostream& out) {
    scene::cache::put(out, key.h);
    scene::cache::put(out, checksum(bytes));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

ModelAligner::ModelAligner(Cloud::ConstPtr model, std::filesystem::path cache_dir)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = std::move(model);
  impl_->cache_dir = std::move(cache_dir);
  impl_->index.build(*impl_->model);
}
ModelAligner::~ModelAligner() = default;
ModelAligner::ModelAligner(ModelAligner&&) noexcept = default;
ModelAligner& ModelAligner::operator=(ModelAligner&&) noexcept = default;

IcpResult ModelAligner::align(const Cloud& source, const IcpOptions& options) const {
  IcpResult result;
  if (source.empty() || impl_->index.empty()) return result;
  std::vector<Eigen::Vector3d> src;
  for (const auto& p : source)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      src.push_back(p.getVector3fMap().cast<double>());
  if (src.size() < 3) return result;
  const std::size_t m = src.size();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<float> query(3 * m), d2(m);
  std::vector<int> nn(m);
  Eigen::Matrix3Xd a(3, m), b(3, m), normal;
  if (options.point_to_plane) {
    std::call_once(impl_->normals_built,
                   [this] { impl_->normals = surface_normals(impl_->model); });
    normal.resize(3, static_cast<Eigen::Index>(m));
  }
  for (int it = 0; it < options.iterations; ++it) {
    // Coarse to fine: the first third of the iterations reach 3x farther, the
    // second 1.5x, so an initial guess a centimetre or two off still converges.
    const double reach = it < options.iterations / 3       ? 3.0
                         : it < 2 * options.iterations / 3 ? 1.5
                                                           : 1.0;
    const double max2 = reach * reach * options.max_distance * options.max_distance;
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector3f q = (T * src[i]).cast<float>();
      query[3 * i] = q.x(), query[3 * i + 1] = q.y(), query[3 * i + 2] = q.z();
    }
    // Farther correspondences are ignored: the k-d tree need not look beyond them.
    impl_->nearest(query, nn, d2, std::nextafter(static_cast<float>(max2), INFINITY));
    int n = 0;
    double sum2 = 0, sum = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (nn[i] < 0 || d2[i] > max2) continue;
      a.col(n) = Eigen::Vector3f(query[3 * i], query[3 * i + 1], query[3 * i + 2]).cast<double>();
      b.col(n) = (*impl_->model)[static_cast<std::size_t>(nn[i])].getVector3fMap().cast<double>();
      if (options.point_to_plane)
        normal.col(n) = impl_->normals[static_cast<std::size_t>(nn[i])].cast<double>();
      sum2 += d2[i];
      sum += std::sqrt(d2[i]);
      ++n;
    }
    result.inlier_fraction = static_cast<double>(n) / m;
    result.rms = n ? std::sqrt(sum2 / n) : 0.0;
    result.cost = (sum + std::sqrt(max2) * static_cast<double>(m - n)) / m;
    if (n < 3) break;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (options.point_to_plane) {
      const Points p = a.leftCols(n), q = b.leftCols(n), normals = normal.leftCols(n);
      step.matrix() = !options.rotate         ? point_to_plane_step<3>(p, q, normals, options.axis)
                      : options.axis.isZero() ? point_to_plane_step<6>(p, q, normals, options.axis)
                                              : point_to_plane_step<4>(p, q, normals, options.axis);
    } else if (options.rotate && !options.axis.isZero()) {
      step.matrix() = align_about_axis(a.leftCols(n), b.leftCols(n), options.axis);
    } else if (options.rotate) {
      step.matrix() = Eigen::umeyama(a.leftCols(n), b.leftCols(n), false);
    } else {
      step.translation() = (b.leftCols(n) - a.leftCols(n)).rowwise().mean();
    }
    if (!step.matrix().allFinite()) break;  // degenerate correspondences: keep the last pose
    T = step * T;
    if (reach == 1.0 && step.translation().norm() < 1e-5 &&
        Eigen::AngleAxisd(step.rotation()).angle() < 1e-4)
      break;
  }
  result.transform = T;
  return result;
}

std::vector<float> ModelAligner::squared_distances(std::vector<float> points) const {
  std::vector<int> nn;
  std::vector<float> d2;
  impl_->nearest(points, nn, d2);
  return d2;
}

}  // namespace sortcell::global
