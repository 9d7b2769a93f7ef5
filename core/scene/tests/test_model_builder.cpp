#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <random>

#include <fmt/format.h>

#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_builder.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::TempDir;

namespace {

// A camera `distance` from `target`, at the given azimuth and elevation (degrees), looking at it.
Eigen::Isometry3d look_at(const Eigen::Vector3d& target, double azimuth, double elevation,
                          double distance) {
  const double a = azimuth * M_PI / 180, e = elevation * M_PI / 180;
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a),
                                          std::sin(e));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, y, z;
  pose.translation() = eye;
  return pose;
}

// What a 320x240 depth camera at `pose` sees of `scene` (common frame): a point z-buffer
// with 3x3 splats, so surfaces hide what is behind them; Gaussian depth noise of `sigma` (m)
// along the line of sight.
Cloud render(const Cloud& scene, const Eigen::Isometry3d& pose, std::mt19937& rng, float sigma) {
  const int w = 320, h = 240;
  const double f = 300, cx = 159.5, cy = 119.5;
  std::vector<float> depth(w * h, std::numeric_limits<float>::infinity());
  const Eigen::Isometry3f to_camera = pose.inverse().cast<float>();
  std::vector<Eigen::Vector3f> camera_points;
  for (const auto& p : scene) camera_points.push_back(to_camera * p.getVector3fMap());
  auto pixel = [&](const Eigen::Vector3f& q, int& u, int& v) {
    if (q.z() <= 0) return false;
    u = static_cast<int>(std::lround(f * q.x() / q.z() + cx));
    v = static_cast<int>(std::lround(f * q.y() / q.z() + cy));
    return u >= 0 && v >= 0 && u < w && v < h;
  };
  for (const auto& q : camera_points) {
    int u, v;
    if (!pixel(q, u, v)) continue;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        depth[vv * w + uu] = std::min(depth[vv * w + uu], q.z());
      }
    }
  }
  std::normal_distribution<float> noise(0.0f, sigma);
  Cloud out;
  for (std::size_t i = 0; i < camera_points.size(); ++i) {
    int u, v;
    const auto& q = camera_points[i];
    if (!pixel(q, u, v) || q.z() > depth[v * w + u] + 0.003f) continue;
    auto p = scene[i];
    p.getVector3fMap() = q * (1.0f + noise(rng) / q.z());
    out.push_back(p);
  }
  return out;
}

// An ellipsoid of semi-axes a, b, c standing on z = 0 at (x0, y0), red.
Cloud ellipsoid(double a, double b, double c, double x0, double y0) {
  Cloud out;
  for (int i = 0; i <= 200; ++i) {
    const double theta = M_PI * i / 200;
    for (int j = 0; j < 400; ++j) {
      const double phi = 2 * M_PI * j / 400;
      pcl::PointXYZRGBA p;
      p.x = static_cast<float>(x0 + a * std::sin(theta) * std::cos(phi));
      p.y = static_cast<float>(y0 + b * std::sin(theta) * std::sin(phi));
      p.z = static_cast<float>(c + c * std::cos(theta));
      p.r = 200;
      p.g = 20;
      p.b = 30;
      p.a = 255;
      out.push_back(p);
    }
  }
  return out;
}

Cloud table(double half, double step) {
  Cloud out;
  for (double x = -half; x <= half; x += step) {
    for (double y = -half; y <= half; y += step) {
      pcl::PointXYZRGBA p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = 0;
      p.r = p.g = p.b = 150;
      p.a = 255;
      out.push_back(p);
    }
  }
  return out;
}

std::string pose_yaml(const Eigen::Isometry3d& pose) {
  std::string out = "[";
  for (int i = 0; i < 16; ++i) out += fmt::format("{}{}", i ? ", " : "", pose.matrix()(i / 4, i % 4));
  return out + "]";
}

// Renders views of `object` on a table into `dir` and writes the build config; returns its path.
std::filesystem::path write_views(const TempDir& dir, const Cloud& object, float sigma,
                                  bool with_object = true) {
  Cloud scene = table(0.25, 0.003);
  if (with_object) scene += object;
  std::mt19937 rng(7);
  std::string views;
  int n = 0;
  for (auto [azimuth, elevation] : {std::pair{0.0, 30.0}, {60.0, 30.0}, {120.0, 30.0},
                                    {180.0, 30.0}, {240.0, 30.0}, {300.0, 30.0}, {30.0, 65.0},
                                    {210.0, 65.0}}) {
    const auto pose = look_at(Eigen::Vector3d(0, 0, 0.03), azimuth, elevation, 0.5);
    const auto file = dir / fmt::format("view_{}.pcd", n++);
    REQUIRE(scene::save_cloud_binary(file, render(scene, pose, rng, sigma)).ok());
    views += fmt::format("  - {{cloud: {}, pose: {}}}\n", file.filename().string(), pose_yaml(pose));
  }
  const auto config = dir / "build.yaml";
  std::ofstream(config) << "id: test_object\ncategory: fruit\nname: apple\ncolour: red\n"
                           "shape: sphere\nsymmetric: true\n"
                           "size_classes: {big: [0.075, 0.1], small: [0.05, 0.075]}\n"
                           "extra: {source: rendered views}\nviews:\n"
                        << views;
  return config;
}

void check_built(const TempDir& dir, const Cloud& object, float sigma = 0.0003f) {
  const auto [truth, truth_centre] = scene::bounding_box(object);
  auto config = scene::read_model_build_config(write_views(dir, object, sigma));
  REQUIRE_MESSAGE(config.ok(), config.message());
  CHECK(config->views.size() == 8);
  scene::ModelBuildReport report;
  auto model = scene::build_model(*config, &report);
  REQUIRE_MESSAGE(model.ok(), model.message());
  MESSAGE("extents " << model->extents.transpose() << " truth " << truth.transpose());
  CHECK((model->extents - truth).cwiseAbs().maxCoeff() < 0.002);  // within 2 mm
  CHECK(model->box_centre.head<2>().norm() < 1e-6);               // centred above the origin
  CHECK(model->box_centre.z() == doctest::Approx(model->extents.z() / 2).epsilon(0.02));
  CHECK(model->name == "apple");
  CHECK(model->size_classes.size() == 2);
  CHECK(model->extra["source"].as<std::string>() == "rendered views");
  CHECK(report.views.size() == 8);
  for (const auto& v : report.views) CHECK(v.object_points > 100);
  REQUIRE(model->normals);
  CHECK(model->normals->size() == model->cloud->size());
  // No table left in the model: no point lies on the table plane z = 0.
  std::size_t on_table = 0;
  for (const auto& p : *model->cloud) on_table += p.z < 0.003f;
  CHECK(on_table == 0);

  REQUIRE(scene::write_model(*model, dir / "out" / "test_object").ok());
  auto back = scene::load_model(dir / "out" / "test_object");
  REQUIRE_MESSAGE(back.ok(), back.message());
  CHECK(back->extents.isApprox(model->extents, 1e-9));
  CHECK(back->cloud->size() == model->cloud->size());
  CHECK(back->symmetric);
}

}  // namespace

TEST_CASE("model build: an ellipsoid's size from rendered views, within 2 mm") {
  TempDir dir;
  check_built(dir, ellipsoid(0.04, 0.034, 0.03, 0.01, -0.015));
}

// The spread of a Kinect v1 at 0.7 m (about 1.5 mm) widens a box measured from raw points by
// 3 to 5 mm; the MLS smoothing of the merged views takes that out.
TEST_CASE("model build: an ellipsoid's size from views with 1.5 mm depth noise, within 2 mm") {
  TempDir dir;
  check_built(dir, ellipsoid(0.035, 0.03, 0.028, -0.005, 0.01), 0.0015f);
}

TEST_CASE("model build: the scanned YCB apple's size from rendered views, within 2 mm") {
  const auto file = scene_test::shared_data() / "ycb_fruit" / "013_apple" / "013_apple_xyzrgba.pcd";
  if (!std::filesystem::exists(file)) {
    MESSAGE("shared data missing, skipped: " << file);
    return;
  }
  auto apple = scene::load_cloud(file);
  REQUIRE_MESSAGE(apple.ok(), apple.message());
  // Stand it on the table (lowest point at z = 0), turned by 25 degrees.
  Cloud object = **apple;
  const auto [extents, centre] = scene::bounding_box(object);
  const Eigen::Isometry3f place =
      (Eigen::Translation3d(0.005, 0.01, extents.z() / 2) *
       Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
       Eigen::Translation3d(-centre))
          .cast<float>();
  for (auto& p : object) p.getVector3fMap() = place * p.getVector3fMap();
  TempDir dir;
  check_built(dir, object);
}

TEST_CASE("model build: bad configs and empty views are reported") {
  TempDir dir;
  const auto config = write_views(dir, Cloud(), 0.0003f, false);
  auto c = scene::read_model_build_config(config);
  REQUIRE_MESSAGE(c.ok(), c.message());
  auto model = scene::build_model(*c);
  REQUIRE_FALSE(model.ok());
  CHECK(model.message().find("view_0.pcd: error: no object cluster") != std::string::npos);

  scene_test::write_text(dir / "bad.yaml", "id: x\nname: y\nvoxl: 0.1\nviews: []\n");
  auto bad = scene::read_model_build_config(dir / "bad.yaml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("bad.yaml:3:1: error: unknown key 'voxl'") != std::string::npos);
  scene_test::write_text(dir / "pose.yaml", "id: x\nname: y\nviews:\n  - {cloud: a.pcd, pose: [1, 2]}\n");
  auto pose = scene::read_model_build_config(dir / "pose.yaml");
  REQUIRE_FALSE(pose.ok());
  CAPTURE(pose.message());
  CHECK(pose.message().find("pose.yaml:4:26: error: pose: expected 16 numbers") != std::string::npos);
}
