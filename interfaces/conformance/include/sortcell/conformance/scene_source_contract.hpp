// The behavioural contract of a SceneSource. Use it beside plugin_contract.hpp:
//
//   struct Traits {
//     using Interface = sortcell::SceneSource;
//     static std::string library();        // the plugin file
//     static std::string frame_params();   // YAML: configured to deliver at least 2 frames
//     // Optional: static void prepare(TestEnvironment& env) writes files, sets services.
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_scene_source_contract, Traits);
//
// Promises checked: every frame has a cloud with a finite point, in the camera's
// optical frame (finite points have z > 0); an organised cloud's width x height is its
// size; intrinsics are positive and T_robot_camera is rigid; origin names the frame;
// stamps come from the context's clock and never decrease.
#pragma once

#include <cmath>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/scene_source.hpp"

TEST_CASE_TEMPLATE_DEFINE("scene source contract", Traits, sortcell_scene_source_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(Traits::library());
  TestEnvironment env;
  prepare<Traits>(env);
  auto source = configured<SceneSource>(*lib, env, Traits::frame_params());

  double last_stamp = -1.0;
  for (int i = 0; i < 2; ++i) {
    CAPTURE(i);
    env.clock().advance(0.5);
    Result<Frame> frame = make_error("not grabbed");
    CHECK_NOTHROW(frame = source->grab());
    REQUIRE_MESSAGE(frame.ok(), (frame.ok() ? std::string() : frame.message()));
    REQUIRE(frame->cloud);
    const Cloud& cloud = *frame->cloud;
    REQUIRE_FALSE(cloud.empty());
    CHECK(static_cast<std::size_t>(cloud.width) * cloud.height == cloud.size());
    std::size_t finite = 0, behind = 0;
    for (const auto& p : cloud) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      ++finite;
      behind += p.z <= 0.0f;
    }
    CHECK(finite > 0);
    CHECK_MESSAGE(behind == 0, behind << " points lie behind the camera (optical frame: z forward)");
    const auto& in = frame->camera.intrinsics;
    CHECK(in.width > 0);
    CHECK(in.height > 0);
    CHECK(in.fx > 0);
    CHECK(in.fy > 0);
    const Eigen::Matrix3d r = frame->camera.T_robot_camera.linear();
    CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(r.determinant() > 0);
    CHECK_FALSE(frame->origin.empty());
    CHECK(frame->stamp >= last_stamp);
    CHECK(frame->stamp <= env.clock().now());
    last_stamp = frame->stamp;
  }
  source->shutdown();
  auto after = source->grab();
  CHECK_FALSE(after.ok());
}
