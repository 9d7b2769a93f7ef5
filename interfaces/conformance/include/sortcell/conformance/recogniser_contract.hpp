// The behavioural contract of a Recogniser. Use it beside plugin_contract.hpp:
//
//   struct Traits {
//     using Interface = sortcell::Recogniser;
//     static std::string library();                  // the plugin file
//     static std::string recognition_params();       // YAML: configured with a library holding
//                                                    // the model below (and maybe others)
//     static sortcell::Cloud::Ptr model_cloud();     // that model's cloud, model frame, z up,
//                                                    // bottom at z = 0
//     static std::string model_name();               // the name it must be reported with
//     static double position_tolerance() { return 0.01; }  // m, box centre to box centre
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_recogniser_contract, Traits);
//
// Frames are rendered here from the model cloud (a z-buffer of its points) into a
// 640x480 Kinect-like camera of the default cell, over the cell's table.
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/recogniser.hpp"

namespace sortcell::conformance {

// The default cell's camera: at (1.25, 0, 0.75) looking at (0.55, 0, 0).
inline Camera default_cell_camera() {
  Camera camera;
  const Eigen::Vector3d eye(1.25, 0.0, 0.75), target(0.55, 0.0, 0.0);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  camera.T_robot_camera.linear() << x, y, z;
  camera.T_robot_camera.translation() = eye;
  return camera;
}

// An organised frame (camera optical frame) of the model at `pose` (robot frame) on
// the table top z = 0 of the default work area (drawn when `table`).
inline Cloud::Ptr render_frame(const Cloud* model, const Eigen::Isometry3d& pose, bool table,
                               const Camera& camera = default_cell_camera()) {
  const auto& in = camera.intrinsics;
  auto cloud = std::make_shared<Cloud>(in.width, in.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> depth(cloud->size(), std::numeric_limits<float>::infinity());
  for (auto& p : *cloud) p.x = p.y = p.z = nan;
  const Eigen::Isometry3d T_camera_robot = camera.T_robot_camera.inverse();
  auto put = [&](const Eigen::Vector3d& robot, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const Eigen::Vector3d c = T_camera_robot * robot;
    if (c.z() <= 0.05) return;
    const int u = static_cast<int>(std::lround(in.fx * c.x() / c.z() + in.cx));
    const int v = static_cast<int>(std::lround(in.fy * c.y() / c.z() + in.cy));
    if (u < 0 || v < 0 || u >= in.width || v >= in.height) return;
    const std::size_t k = static_cast<std::size_t>(v) * in.width + u;
    if (c.z() >= depth[k]) return;
    depth[k] = static_cast<float>(c.z());
    auto& p = (*cloud)[k];
    p.x = static_cast<float>(c.x()), p.y = static_cast<float>(c.y()),
    p.z = static_cast<float>(c.z());
    p.r = r, p.g = g, p.b = b, p.a = 255;
  };
  if (table) {
    const Eigen::Vector3d eye = camera.T_robot_camera.translation();
    for (int v = 0; v < in.height; ++v)
      for (int u = 0; u < in.width; ++u) {
        const Eigen::Vector3d ray = camera.T_robot_camera.linear() *
                                    Eigen::Vector3d((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1.0);
        if (ray.z() >= 0) continue;
        const Eigen::Vector3d hit = eye + (-eye.z() / ray.z()) * ray;
        if (hit.x() < 0.2 || hit.x() > 0.9 || std::abs(hit.y()) > 0.5) continue;
        put(hit, 170, 150, 120);
      }
  }
  if (model) {
    // Every model point is splatted over its pixel's neighbours too (half a pixel each
    // way), so that a sparse cloud has no holes and its outline no bias.
    for (const auto& p : *model) {
      if (!std::isfinite(p.x)) continue;
      const Eigen::Vector3d robot = pose * Eigen::Vector3d(p.x, p.y, p.z);
      put(robot, p.r, p.g, p.b);
      const Eigen::Vector3d c = T_camera_robot * robot;
      const double pixel = c.z() / in.fx;
      for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-0.5, 0, 0),
                                       Eigen::Vector3d(0, 0.5, 0), Eigen::Vector3d(0, -0.5, 0)})
        put(camera.T_robot_camera * (c + pixel * d), p.r, p.g, p.b);
    }
  }
  cloud->is_dense = false;
  return cloud;
}

inline Frame make_frame(Cloud::Ptr cloud, const std::string& origin) {
  Frame frame;
  frame.cloud = std::move(cloud);
  frame.camera = default_cell_camera();
  frame.origin = origin;
  return frame;
}

// Objects the recogniser claims to know (neither unknown nor containers).
inline std::vector<SceneObject> named(const Recognition& r) {
  std::vector<SceneObject> out;
  for (const auto& o : r.objects)
    if (o.name != "unknown" && o.category != "unknown" && o.category != "container")
      out.push_back(o);
  return out;
}

template <class Traits, class = void>
struct position_tolerance {
  static double value() { return 0.01; }
};
template <class Traits>
struct position_tolerance<Traits, std::void_t<decltype(Traits::position_tolerance())>> {
  static double value() { return Traits::position_tolerance(); }
};

}  // namespace sortcell::conformance

TEST_CASE_TEMPLATE_DEFINE("recogniser contract", Traits, sortcell_recogniser_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(Traits::library());
  TestEnvironment env;
  auto recogniser = configured<Recogniser>(*lib, env, Traits::recognition_params());
  const Cloud::Ptr model = Traits::model_cloud();
  REQUIRE(model);
  REQUIRE_FALSE(model->empty());
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto& p : *model) {
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  const Eigen::Vector3d box_centre = (0.5f * (lo + hi)).cast<double>();

  SUBCASE("the model on the table is found at its pose, once") {
    for (const Eigen::Vector3d& at :
         {Eigen::Vector3d(0.55, 0.0, 0.0), Eigen::Vector3d(0.4, 0.2, 0.0),
          Eigen::Vector3d(0.7, -0.25, 0.0)}) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() = at;
      auto result =
          recogniser->recognise(make_frame(render_frame(model.get(), pose, true), "model"));
      REQUIRE_MESSAGE(result.ok(), (result.ok() ? std::string() : result.message()));
      const auto objects = named(*result);
      INFO("model at " << at.transpose());
      REQUIRE(objects.size() == 1);
      CHECK(objects[0].name == Traits::model_name());
      const Eigen::Vector3d expected = pose * box_centre;
      const double error = (objects[0].pose.translation() - expected).norm();
      CHECK_MESSAGE(error <= position_tolerance<Traits>::value(),
                    "centre " << objects[0].pose.translation().transpose() << " expected "
                              << expected.transpose());
      CHECK(objects[0].confidence >= 0.0);
      CHECK(objects[0].confidence <= 1.0);
      CHECK_FALSE(result->stage_ms.empty());
      for (const auto& [stage, ms] : result->stage_ms) CHECK(ms >= 0.0);
    }
  }

  SUBCASE("nothing is found in an empty frame or on a bare table") {
    auto empty = recogniser->recognise(make_frame(render_frame(nullptr, {}, false), "empty"));
    REQUIRE(empty.ok());
    CHECK(named(*empty).empty());
    auto table = recogniser->recognise(make_frame(render_frame(nullptr, {}, true), "table"));
    REQUIRE(table.ok());
    CHECK(named(*table).empty());
    auto zero = recogniser->recognise(make_frame(std::make_shared<Cloud>(), "no points"));
    if (zero.ok()) CHECK(named(*zero).empty());
  }

  SUBCASE("a frame without a cloud is an error, not a crash") {
    Frame frame;
    frame.origin = "nothing";
    Result<Recognition> result = make_error("not run");
    CHECK_NOTHROW(result = recogniser->recognise(frame));
    CHECK_FALSE(result.ok());
  }

  SUBCASE("NaNs, black points and an unorganised cloud cause no crash") {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
    auto cloud = render_frame(model.get(), pose, true);
    std::mt19937 rng(7);
    std::bernoulli_distribution hole(0.05);
    for (auto& p : *cloud) {
      if (hole(rng)) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      p.r = p.g = p.b = 0;
    }
    Result<Recognition> result = make_error("not run");
    CHECK_NOTHROW(result = recogniser->recognise(make_frame(cloud, "no colour")));
    if (!result.ok()) CHECK_FALSE(result.message().empty());

    auto flat = std::make_shared<Cloud>();
    const auto organised = render_frame(model.get(), pose, true);  // alive through the loop
    for (const auto& p : *organised)
      if (std::isfinite(p.x)) flat->push_back(p);
    auto unorganised = recogniser->recognise(make_frame(flat, "unorganised"));
    REQUIRE_MESSAGE(unorganised.ok(), (unorganised.ok() ? std::string() : unorganised.message()));
    CHECK(named(*unorganised).size() == 1);
  }
}
