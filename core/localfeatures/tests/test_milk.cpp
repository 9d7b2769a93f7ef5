// The real PCL Kinect scene: both milk-carton models must be found at their
// true poses. The scene is cut to a box around the carton (with the table and
// a margin) so the test stays fast under the sanitizers.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/common/transforms.h>

#include <doctest/doctest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "sortcell/localfeatures/pipeline.hpp"
#include "sortcell/scene/cloud_io.hpp"

namespace fs = std::filesystem;
using namespace sortcell;
using namespace sortcell::localfeatures;

namespace {

const fs::path kPcl = fs::path(SORTCELL_SHARED_DATA) / "pcl";
const double kMargin = 0.08;  // around the carton: table, and parts of its neighbours

Eigen::Isometry3d read_pose(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  Eigen::Matrix4d m;
  int row = 0;
  while (row < 4 && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    for (int c = 0; c < 4; ++c) s >> m(row, c);
    ++row;
  }
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  return pose;
}

// The scene's points inside the model's box (at its true pose) grown by `margin`;
// the others become NaN, so the cloud stays organised.
Cloud::Ptr cut_scene(const Cloud& scene, const Cloud& model_in_scene, double margin) {
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(model_in_scene, lo, hi);
  auto cut = std::make_shared<Cloud>(scene);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto& p : cut->points) {
    const bool inside = p.x > lo.x() - margin && p.x < hi.x() + margin && p.y > lo.y() - margin &&
                        p.y < hi.y() + margin && p.z > lo.z() - margin && p.z < hi.z() + margin;
    if (!inside) p.x = p.y = p.z = nan;
  }
  return cut;
}

// Quiet unless SORTCELL_TEST_LOG is set.
std::shared_ptr<spdlog::logger> test_logger() {
  if (std::getenv("SORTCELL_TEST_LOG")) {
    auto log = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    log->set_level(spdlog::level::debug);
    return log;
  }
  return std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

Options milk_options(DescriptorKind kind) {
  Options o;
  o.descriptor = kind;
  o.crop_to_table = false;      // camera frame, no cell table
  o.plane_max_tilt_deg = 0.0;   // the table's normal is not the robot's z here
  o.upright_hypotheses = 0;     // nor is "upright"
  o.voxel = 0.004;
  return o;
}

struct PoseError {
  double translation = 0, rotation_deg = 0;
};

// Error at the model's centroid, and the angle between the rotations.
PoseError error_of(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth,
                   const Cloud& model) {
  Eigen::Vector4f c;
  pcl::compute3DCentroid(model, c);
  const Eigen::Vector3d centre = c.head<3>().cast<double>();
  PoseError e;
  e.translation = (estimate * centre - truth * centre).norm();
  const Eigen::AngleAxisd delta(estimate.linear().transpose() * truth.linear());
  e.rotation_deg = delta.angle() * 180.0 / M_PI;
  return e;
}

void check_milk(DescriptorKind kind, const fs::path& model_file, const Eigen::Isometry3d& truth) {
  auto scene = scene::load_cloud(kPcl / "milk_cartoon_all_small_clorox.pcd");
  auto model = scene::load_cloud(model_file);
  REQUIRE(scene.ok());
  REQUIRE(model.ok());
  Cloud model_in_scene;
  pcl::transformPointCloud(**model, model_in_scene, truth.matrix().cast<float>());
  const auto cut = cut_scene(**scene, model_in_scene, kMargin);

  auto logger = test_logger();
  auto pipeline = Pipeline::create(milk_options(kind), {{"milk", *model}}, {}, logger);
  REQUIRE_MESSAGE(pipeline.ok(), (pipeline.ok() ? std::string() : pipeline.message()));
  auto out = (*pipeline)->run(*cut, Eigen::Vector3d::Zero(), CellGeometry{});
  REQUIRE(out.ok());
  for (const auto& [stage, ms] : out->stage_ms) MESSAGE(stage << ": " << ms << " ms");
  REQUIRE(out->detections.size() == 1);  // the carton, and no false positive
  const auto& d = out->detections.front();
  const PoseError e = error_of(d.pose, truth, **model);
  MESSAGE(std::string(to_string(kind)) << " " << model_file.filename().string() << ": translation "
                          << e.translation * 1000 << " mm, rotation " << e.rotation_deg
                          << " deg, fitness " << d.fitness);
  CHECK(e.translation < 0.005);
  CHECK(e.rotation_deg < 2.0);
}

}  // namespace

TEST_CASE("milk scene: both carton models at their true poses") {
  if (!fs::exists(kPcl / "milk_cartoon_all_small_clorox.pcd")) {
    MESSAGE("shared data missing: skipped");
    return;
  }
  const auto tutorial = kPcl / "data_repo_tutorials/correspondence_grouping/milk.pcd";
  const auto tutorial_truth = read_pose(kPcl / "gt_tutorial_milk_to_test_scene.txt");
  for (auto kind : {DescriptorKind::ColorShot, DescriptorKind::Fpfh}) {
    SUBCASE(to_string(kind)) {
      check_milk(kind, kPcl / "milk_color.pcd", Eigen::Isometry3d::Identity());
      check_milk(kind, tutorial, tutorial_truth);
    }
  }
}
