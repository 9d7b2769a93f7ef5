#include "descriptors.hpp"

#include <pcl/features/cvfh.h>
#include <pcl/features/esf.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>

#include <numeric>

namespace sortcell::global {
namespace {

using Point = pcl::PointXYZRGBA;

std::vector<float> normalised(const float* bins, std::size_t n) {
  std::vector<float> out(bins, bins + n);
  const float sum = std::accumulate(out.begin(), out.end(), 0.f);
  if (sum > 0.f)
    for (auto& v : out) v /= sum;
  return out;
}

}  // namespace

Result<Descriptor> parse_descriptor(const std::string& name) {
  if (name == "none") return Descriptor::None;
  if (name == "vfh") return Descriptor::Vfh;
  if (name == "cvfh") return Descriptor::Cvfh;
  if (name == "esf") return Descriptor::Esf;
  return make_error("unknown descriptor '" + name + "' (expected none, vfh, cvfh or esf)");
}

std::vector<float> describe(const Cloud& points, const Eigen::Vector3f& viewpoint,
                            const DescriptorOptions& options) {
  if (options.kind == Descriptor::None || points.size() < 10) return {};
  auto cloud = std::make_shared<Cloud>();
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(Cloud::ConstPtr(&points, [](const Cloud*) {}));
  const float leaf = static_cast<float>(options.voxel);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*cloud);
  if (cloud->size() < 10) return {};

  if (options.kind == Descriptor::Esf) {
    pcl::ESFEstimation<Point, pcl::ESFSignature640> esf;
    esf.setInputCloud(cloud);
    pcl::PointCloud<pcl::ESFSignature640> out;
    esf.compute(out);
    if (out.empty()) return {};
    return normalised(out[0].histogram, 640);
  }

  auto tree = std::make_shared<pcl::search::KdTree<Point>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<Point, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(options.normal_radius);
  ne.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  ne.compute(*normals);
  // Points without a normal (too few neighbours) would poison the histograms.
  auto good = std::make_shared<Cloud>();
  auto good_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& n = (*normals)[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
      continue;
    good->push_back((*cloud)[i]);
    good_normals->push_back(n);
  }
  if (good->size() < 10) return {};
  tree->setInputCloud(good);
  pcl::PointCloud<pcl::VFHSignature308> out;
  if (options.kind == Descriptor::Vfh) {
    pcl::VFHEstimation<Point, pcl::Normal, pcl::VFHSignature308> vfh;
    vfh.setInputCloud(good);
    vfh.setInputNormals(good_normals);
    vfh.setSearchMethod(tree);
    vfh.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
    vfh.setNormalizeBins(true);
    vfh.compute(out);
  } else {
    pcl::CVFHEstimation<Point, pcl::Normal, pcl::VFHSignature308> cvfh;
    cvfh.setInputCloud(good);
    cvfh.setInputNormals(good_normals);
    cvfh.setSearchMethod(tree);
    cvfh.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
    cvfh.setEPSAngleThreshold(static_cast<float>(5.0 / 180.0 * M_PI));
    cvfh.setCurvatureThreshold(1.0f);
    cvfh.setNormalizeBins(true);
    cvfh.compute(out);
  }
  if (out.empty()) return {};
  return normalised(out[0].histogram, 308);  // CVFH: the first (largest) smooth region
}

}  // namespace sortcell::global
