#include "features.hpp"

#include <pcl/console/print.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/keypoints/iss_3d.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

namespace sortcell::localfeatures::detail {
namespace {

// SHOT warns of every keypoint with a NaN normal in its support (depth edges): it
// skips those normals, so the warnings say nothing a caller can act on. PCL's level
// is one global: the outermost of concurrent pipelines restores it.
class QuietPclWarnings {
 public:
  QuietPclWarnings() {
    const std::lock_guard lock(mutex_);
    if (depth_++ == 0) {
      saved_ = pcl::console::getVerbosityLevel();
      pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
    }
  }
  ~QuietPclWarnings() {
    const std::lock_guard lock(mutex_);
    if (--depth_ == 0) pcl::console::setVerbosityLevel(saved_);
  }
  QuietPclWarnings(const QuietPclWarnings&) = delete;
  QuietPclWarnings& operator=(const QuietPclWarnings&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int depth_ = 0;
  static inline pcl::console::VERBOSITY_LEVEL saved_ = pcl::console::L_INFO;
};

}  // namespace

int descriptor_dimension(DescriptorKind kind) {
  return kind == DescriptorKind::ColorShot ? 1344 : 33;
}

Normals::Ptr estimate_normals(const Cloud& cloud, double radius, const Eigen::Vector3f& viewpoint,
                              bool outward, int threads) {
  auto normals = std::make_shared<Normals>();
  pcl::NormalEstimationOMP<pcl::PointXYZRGBA, pcl::Normal> estimation(threads);
  estimation.setInputCloud(cloud.makeShared());
  estimation.setRadiusSearch(radius);
  estimation.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  estimation.compute(*normals);
  if (outward) {
    for (auto& n : normals->points) {
      n.normal_x = -n.normal_x;
      n.normal_y = -n.normal_y;
      n.normal_z = -n.normal_z;
    }
  }
  return normals;
}

namespace {

// One keypoint per occupied cell of a grid: the point nearest the cell's centroid.
void add_uniform(const Cloud& cloud, const pcl::Indices& region, double spacing,
                 pcl::Indices& out) {
  using Key = std::tuple<int, int, int>;
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::vector<int> members;
  };
  std::map<Key, Cell> cells;  // ordered: deterministic output
  for (int i : region) {
    const Eigen::Vector3f p = cloud[i].getVector3fMap();
    Key key{static_cast<int>(std::floor(p.x() / spacing)),
            static_cast<int>(std::floor(p.y() / spacing)),
            static_cast<int>(std::floor(p.z() / spacing))};
    Cell& cell = cells[key];
    cell.sum += p.cast<double>();
    cell.members.push_back(i);
  }
  for (const auto& [key, cell] : cells) {
    const Eigen::Vector3d centre = cell.sum / static_cast<double>(cell.members.size());
    int best = cell.members.front();
    double best_d = std::numeric_limits<double>::max();
    for (int i : cell.members) {
      const double d = (cloud[i].getVector3fMap().cast<double>() - centre).squaredNorm();
      if (d < best_d) best_d = d, best = i;
    }
    out.push_back(best);
  }
}

}  // namespace

pcl::Indices detect_keypoints(const Cloud& cloud, const Normals& /*normals*/,
                              const std::vector<pcl::Indices>& regions, const Options& options) {
  pcl::Indices keypoints;
  if (options.keypoints == KeypointMethod::Uniform) {
    for (const auto& region : regions)
      add_uniform(cloud, region, options.keypoint_spacing, keypoints);
    return keypoints;
  }
  std::vector<int> region_of(cloud.size(), -1);
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (int i : regions[r]) region_of[i] = static_cast<int>(r);

  auto input = cloud.makeShared();
  pcl::ISSKeypoint3D<pcl::PointXYZRGBA, pcl::PointXYZRGBA> iss;
  iss.setInputCloud(input);
  iss.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZRGBA>>());
  iss.setSalientRadius(options.iss_salient_radius);
  iss.setNonMaxRadius(options.iss_nonmax_radius);
  iss.setThreshold21(options.iss_threshold21);
  iss.setThreshold32(options.iss_threshold32);
  iss.setMinNeighbors(options.iss_min_neighbours);
  iss.setNumberOfThreads(static_cast<unsigned>(options.threads));
  Cloud found;
  iss.compute(found);
  std::vector<pcl::Indices> per_region(regions.size());
  if (const auto indices = iss.getKeypointsIndices()) {
    for (int i : indices->indices)
      if (i >= 0 && region_of[i] >= 0) per_region[region_of[i]].push_back(i);
  }
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (static_cast<int>(per_region[r].size()) < options.min_region_keypoints)
      add_uniform(cloud, regions[r], options.keypoint_spacing, per_region[r]);
    keypoints.insert(keypoints.end(), per_region[r].begin(), per_region[r].end());
  }
  return keypoints;
}

namespace {

template <class Signature>
const float* histogram(const Signature& s);
template <>
const float* histogram(const pcl::SHOT1344& s) {
  return s.descriptor;
}
template <>
const float* histogram(const pcl::FPFHSignature33& s) {
  return s.histogram;
}

// Copies finite, non-zero descriptors into rows and drops the other keypoints.
template <class Signature>
Descriptors flatten(const pcl::PointCloud<Signature>& computed, int dimension,
                    pcl::Indices& keypoints) {
  Descriptors out;
  out.dimension = dimension;
  pcl::Indices kept;
  for (std::size_t k = 0; k < computed.size() && k < keypoints.size(); ++k) {
    const float* h = histogram(computed[k]);
    double norm = 0.0;
    bool finite = true;
    for (int d = 0; d < dimension; ++d) {
      if (!std::isfinite(h[d])) finite = false;
      norm += static_cast<double>(h[d]) * h[d];
    }
    if (!finite || norm <= 1e-12) continue;
    const float scale = static_cast<float>(1.0 / std::sqrt(norm));
    for (int d = 0; d < dimension; ++d) out.values.push_back(h[d] * scale);
    kept.push_back(keypoints[k]);
  }
  keypoints = std::move(kept);
  return out;
}

// Descriptors only for keypoints with a normal: PCL's estimators reject NaN normals.
template <class Estimator, class Signature>
Descriptors compute(Estimator& estimator, const Cloud& cloud, const Normals& normals,
                    pcl::Indices& keypoints, const Options& options, int dimension) {
  pcl::Indices usable;
  for (int i : keypoints)
    if (std::isfinite(normals[i].normal_x)) usable.push_back(i);
  keypoints = usable;
  if (keypoints.empty()) return Descriptors{dimension, {}};
  estimator.setInputCloud(cloud.makeShared());
  estimator.setInputNormals(normals.makeShared());
  estimator.setIndices(std::make_shared<pcl::Indices>(keypoints));
  estimator.setRadiusSearch(options.descriptor_radius);
  estimator.setNumberOfThreads(static_cast<unsigned>(options.threads));
  pcl::PointCloud<Signature> computed;
  estimator.compute(computed);
  return flatten(computed, dimension, keypoints);
}

}  // namespace

Descriptors describe(const Cloud& cloud, const Normals& normals, pcl::Indices& keypoints,
                     const Options& options) {
  const int dimension = descriptor_dimension(options.descriptor);
  if (options.descriptor == DescriptorKind::ColorShot) {
    pcl::SHOTColorEstimationOMP<pcl::PointXYZRGBA, pcl::Normal, pcl::SHOT1344> shot;
    const QuietPclWarnings quiet;
    return compute<decltype(shot), pcl::SHOT1344>(shot, cloud, normals, keypoints, options,
                                                  dimension);
  }
  pcl::FPFHEstimationOMP<pcl::PointXYZRGBA, pcl::Normal, pcl::FPFHSignature33> fpfh;
  return compute<decltype(fpfh), pcl::FPFHSignature33>(fpfh, cloud, normals, keypoints, options,
                                                       dimension);
}

}  // namespace sortcell::localfeatures::detail
