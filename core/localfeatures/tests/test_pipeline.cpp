// Edge cases of the pipeline on small synthetic clouds.
#include <doctest/doctest.h>
#include <pcl/common/transforms.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>

#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/conformance/test_models.hpp"
#include "sortcell/localfeatures/pipeline.hpp"

using namespace sortcell;
using namespace sortcell::localfeatures;

namespace {

std::shared_ptr<spdlog::logger> quiet() {
  if (std::getenv("SORTCELL_TEST_LOG")) {
    auto log =
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    log->set_level(spdlog::level::debug);
    return log;
  }
  return std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

pcl::PointXYZRGBA point(double x, double y, double z, std::uint8_t r = 200) {
  pcl::PointXYZRGBA p;
  p.x = static_cast<float>(x), p.y = static_cast<float>(y), p.z = static_cast<float>(z);
  p.r = r, p.g = 60, p.b = 40, p.a = 255;
  return p;
}

// A box-shaped model (five faces of a 6 x 4 x 8 cm box), 2 mm spacing.
Cloud::Ptr box_model() {
  auto cloud = std::make_shared<Cloud>();
  const double a = 0.06, b = 0.04, c = 0.08, s = 0.002;
  for (double u = 0; u <= a; u += s)
    for (double v = 0; v <= b; v += s) cloud->push_back(point(u, v, c, 220));
  for (double u = 0; u <= a; u += s)
    for (double w = 0; w <= c; w += s) {
      cloud->push_back(point(u, 0, w, 180));
      cloud->push_back(point(u, b, w, 160));
    }
  for (double v = 0; v <= b; v += s)
    for (double w = 0; w <= c; w += s) {
      cloud->push_back(point(0, v, w, 140));
      cloud->push_back(point(a, v, w, 120));
    }
  return cloud;
}

// The table top of the default cell, 4 mm spacing, robot frame.
Cloud::Ptr table() {
  auto cloud = std::make_shared<Cloud>();
  for (double x = 0.3; x < 0.8; x += 0.004)
    for (double y = -0.3; y < 0.3; y += 0.004) cloud->push_back(point(x, y, 0.0, 90));
  return cloud;
}

const Eigen::Vector3d kCamera(1.25, 0.0, 0.75);

Options fast_options() {
  Options o;
  o.ransac_iterations = 500;
  return o;
}

std::unique_ptr<Pipeline> make(DescriptorKind kind) {
  Options o = fast_options();
  o.descriptor = kind;
  auto p = Pipeline::create(o, {{"box", box_model()}}, {}, quiet());
  REQUIRE(p.ok());
  return std::move(*p);
}

}  // namespace

TEST_CASE("a table without objects gives nothing") {
  auto p = make(DescriptorKind::ColorShot);
  auto out = p->run(*table(), kCamera, CellGeometry{});
  REQUIRE(out.ok());
  CHECK(out->detections.empty());
  CHECK(out->unmatched.empty());
  CHECK(out->stage_ms.size() == 8);
}

TEST_CASE("an all-NaN cloud gives nothing and no error") {
  auto p = make(DescriptorKind::Fpfh);
  Cloud nan_cloud(64, 48);
  for (auto& q : nan_cloud.points) q.x = q.y = q.z = std::numeric_limits<float>::quiet_NaN();
  auto out = p->run(nan_cloud, kCamera, CellGeometry{});
  REQUIRE(out.ok());
  CHECK(out->detections.empty());
}

TEST_CASE("points on a line (no normals) do not crash") {
  auto p = make(DescriptorKind::ColorShot);
  Cloud line;
  for (double x = 0.4; x < 0.6; x += 0.001) line.push_back(point(x, 0.0, 0.05));
  auto out = p->run(line, kCamera, CellGeometry{});
  REQUIRE(out.ok());
  CHECK(out->detections.empty());
}

TEST_CASE("the box model standing on the table is found where it stands") {
  for (auto kind : {DescriptorKind::ColorShot, DescriptorKind::Fpfh}) {
    CAPTURE(to_string(kind));
    auto p = make(kind);
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translate(Eigen::Vector3d(0.5, 0.1, 0.0))
        .rotate(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
    auto scene = table();
    // Only the faces the camera sees, as a sensor would.
    const auto model = box_model();
    for (const auto& q : model->points) {
      const Eigen::Vector3d w = truth * q.getVector3fMap().cast<double>();
      const Eigen::Vector3d centre = truth * Eigen::Vector3d(0.03, 0.02, 0.04);
      if ((w - centre).dot(kCamera - centre) <= 0.0) continue;
      auto s = q;
      s.getVector3fMap() = w.cast<float>();
      scene->push_back(s);
    }
    auto out = p->run(*scene, kCamera, CellGeometry{});
    REQUIRE(out.ok());
    REQUIRE(out->detections.size() == 1);
    const auto& d = out->detections.front();
    const Eigen::Vector3d centre(0.03, 0.02, 0.04);
    CHECK((d.pose * centre - truth * centre).norm() < 0.01);
    CHECK(d.fitness > 0.5);
  }
}

TEST_CASE("a model without points is refused") {
  auto p = Pipeline::create(fast_options(), {{"empty", std::make_shared<Cloud>()}}, {}, quiet());
  REQUIRE_FALSE(p.ok());
  CHECK(p.message().find("empty") != std::string::npos);
}

TEST_CASE("a rendered ball on the rendered table is found (contract scene)") {
  const auto model = std::make_shared<Cloud>();
  const int n = 6000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rr = std::sqrt(1 - z * z);
    const double shade = 0.75 + 0.25 * z;
    model->push_back(point(0.04 * rr * std::cos(golden * i), 0.04 * rr * std::sin(golden * i),
                           0.036 * z + 0.036, static_cast<std::uint8_t>(200 * shade)));
  }
  Options o = fast_options();
  auto p = Pipeline::create(o, {{"ball", model}}, {}, quiet());
  REQUIRE(p.ok());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
  const auto camera = conformance::default_cell_camera();
  const auto frame = conformance::render_frame(model.get(), pose, true, camera);
  Cloud robot;
  pcl::transformPointCloud(*frame, robot, camera.T_robot_camera.matrix().cast<float>());
  auto out = (*p)->run(robot, camera.T_robot_camera.translation(), CellGeometry{});
  REQUIRE(out.ok());
  REQUIRE(out->detections.size() == 1);
  const Eigen::Vector3d centre(0, 0, 0.036);
  CHECK((out->detections[0].pose * centre - pose * centre).norm() < 0.005);
}

namespace {

// A sphere of radius `r` resting on z = 0, in one colour, lit from above.
Cloud::Ptr ball(double r, std::uint8_t red, std::uint8_t green, std::uint8_t blue) {
  return sortcell::conformance::ellipsoid(r, r, r, red, green, blue);
}

// The index of the model found in `shown` rendered at (0.55, 0, 0), or -1.
int found_model(const Options& o, std::vector<Model> models, const Cloud& shown,
                double brightness = 1.0) {
  auto p = Pipeline::create(o, std::move(models), {}, quiet());
  REQUIRE(p.ok());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
  const auto camera = conformance::default_cell_camera();
  const auto frame = conformance::render_frame(&shown, pose, true, camera);
  Cloud robot;
  pcl::transformPointCloud(*frame, robot, camera.T_robot_camera.matrix().cast<float>());
  for (auto& q : robot.points) {
    q.r = static_cast<std::uint8_t>(q.r * brightness);
    q.g = static_cast<std::uint8_t>(q.g * brightness);
    q.b = static_cast<std::uint8_t>(q.b * brightness);
  }
  auto out = (*p)->run(robot, camera.T_robot_camera.translation(), CellGeometry{});
  REQUIRE(out.ok());
  if (out->detections.size() != 1) return -1;
  return static_cast<int>(out->detections.front().model);
}

}  // namespace

TEST_CASE("of two models of one shape the scene's colour wins, also under dimmer light") {
  const auto red = ball(0.035, 200, 50, 40), yellow = ball(0.035, 210, 190, 40);
  for (auto kind : {DescriptorKind::ColorShot, DescriptorKind::Fpfh}) {
    CAPTURE(to_string(kind));
    Options o = fast_options();
    o.descriptor = kind;
    CHECK(found_model(o, {{"red", red}, {"yellow", yellow}}, *yellow, 0.6) == 1);
    CHECK(found_model(o, {{"yellow", yellow}, {"red", red}}, *red, 0.6) == 1);
  }
}

TEST_CASE("with size estimation, the model of the seen size wins over a scaled rival") {
  const auto big = ball(0.04, 200, 60, 40), small = ball(0.03, 200, 60, 40);
  Options o = fast_options();
  o.estimate_scale = true;
  CHECK(found_model(o, {{"big", big}, {"small", small}}, *small) == 1);
  CHECK(found_model(o, {{"small", small}, {"big", big}}, *big) == 1);
}

TEST_CASE("two pipelines built alike give the same answer on the same scene") {
  // Each create() builds its own search structures: randomised ones (FLANN's forest
  // shuffles with std::random_device) made the two disagree.
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translate(Eigen::Vector3d(0.45, -0.05, 0.0))
      .rotate(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()));
  auto scene = table();
  for (auto q : box_model()->points) {
    q.getVector3fMap() = (truth * q.getVector3fMap().cast<double>()).cast<float>();
    scene->push_back(q);
  }
  auto first = make(DescriptorKind::ColorShot)->run(*scene, kCamera, CellGeometry{});
  auto second = make(DescriptorKind::ColorShot)->run(*scene, kCamera, CellGeometry{});
  REQUIRE(first.ok());
  REQUIRE(second.ok());
  REQUIRE(!first->detections.empty());
  REQUIRE(first->detections.size() == second->detections.size());
  for (std::size_t i = 0; i < first->detections.size(); ++i) {
    CHECK(first->detections[i].pose.matrix() == second->detections[i].pose.matrix());
    CHECK(first->detections[i].fitness == second->detections[i].fitness);
  }
}
