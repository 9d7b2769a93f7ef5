// The generic and SceneSource contracts, and the synthetic source's closed loop with
// the simulated world, on the real plugin.
#include <cmath>
#include <fstream>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/scene_source_contract.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/world.hpp"

namespace {

namespace fs = std::filesystem;
using sortcell::Frame;
using sortcell::SceneSource;
using sortcell::conformance::TestEnvironment;

// Worlds live until the process ends: a plugin instance may outlive its test's scope.
std::vector<std::unique_ptr<sortcell::scene::SimWorld>> g_worlds;

// A simulated world with a red apple and a lemon at known places, baskets left and right.
sortcell::scene::SimWorld& make_world(TestEnvironment& env) {
  auto world = sortcell::scene::SimWorld::open(env.root() / "state", env.cell());
  REQUIRE_MESSAGE(world.ok(), (world.ok() ? "" : world.message()));
  sortcell::scene::WorldSpec spec = sortcell::scene::default_world_spec();
  for (auto [name, x, y] : {std::tuple{"apple", 0.55, 0.1}, std::tuple{"lemon", 0.45, -0.15}}) {
    sortcell::scene::WorldObjectSpec o;
    o.name = name;
    o.pose = sortcell::scene::pose_from_xyz_rpy(x, y, 0.0, 0, 0, 0);
    spec.objects.push_back(o);
  }
  auto cell = sortcell::render::complete_cell(env.cell());
  auto objects = sortcell::render::place_objects(spec, cell, 1);
  REQUIRE_MESSAGE(objects.ok(), (objects.ok() ? "" : objects.message()));
  auto destinations = sortcell::scene::place_destinations(spec, cell);
  REQUIRE(destinations.ok());
  REQUIRE((*world)->reset(*objects, *destinations).ok());
  env.context().world = world->get();
  g_worlds.push_back(std::move(*world));
  return *g_worlds.back();
}

struct SyntheticTraits {
  using Interface = SceneSource;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static void prepare(TestEnvironment& env) { make_world(env); }
  static std::string valid_params() { return "{seed: 3, noise: true}"; }
  static std::string frame_params() { return valid_params(); }
  static std::vector<std::string> invalid_params() {
    return {"{seed: -1}", "{noise: 'loud'}", "{camera: '/nonexistent/camera.yaml'}",
            "{assets: '/nonexistent/assets'}", "{sede: 3}"};
  }
  static bool exercise(SceneSource& s, TestEnvironment&) { return s.grab().ok(); }
};

std::shared_ptr<SceneSource> open_source(TestEnvironment& env, const std::string& yaml) {
  auto lib = sortcell::conformance::open_library(SORTCELL_TEST_PLUGIN);
  return sortcell::conformance::configured<SceneSource>(*lib, env, yaml);
}

// Points of the frame, in the robot frame, above the table within `radius` of (x, y).
int points_near(const Frame& f, double x, double y, double radius) {
  int n = 0;
  for (const auto& p : f.cloud->points) {
    if (!std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = f.camera.T_robot_camera * Eigen::Vector3d(p.x, p.y, p.z);
    n += q.z() > 0.015 && std::hypot(q.x() - x, q.y() - y) < radius;
  }
  return n;
}

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, SyntheticTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_scene_source_contract, SyntheticTraits);

TEST_CASE("a picked object is gone from the next frame") {
  TestEnvironment env;
  auto& world = make_world(env);
  auto source = open_source(env, "{seed: 5}");
  auto before = source->grab();
  REQUIRE(before.ok());
  CHECK(before->cloud->width == 640);
  CHECK(before->cloud->height == 480);
  const int apple_before = points_near(*before, 0.55, 0.1, 0.06);
  const int lemon_before = points_near(*before, 0.45, -0.15, 0.05);
  CHECK(apple_before > 300);
  CHECK(lemon_before > 200);

  auto grasped = world.grasp_at({0.55, 0.1, 0.2}, 0.05);
  REQUIRE_MESSAGE(grasped.ok(), (grasped.ok() ? "" : grasped.message()));
  auto after = source->grab();
  REQUIRE(after.ok());
  CHECK(points_near(*after, 0.55, 0.1, 0.06) == 0);
  CHECK(points_near(*after, 0.45, -0.15, 0.05) > 0.8 * lemon_before);
  CHECK(after->origin.find("revision") != std::string::npos);
}

TEST_CASE("noise off gives the ideal frame, and the seed fixes the noise") {
  TestEnvironment env;
  make_world(env);
  auto a = open_source(env, "{seed: 9}")->grab();
  auto b = open_source(env, "{seed: 9}")->grab();
  auto ideal = open_source(env, "{noise: false}")->grab();
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(ideal.ok());
  std::size_t same = 0, differ = 0;
  for (std::size_t i = 0; i < a->cloud->size(); ++i) {
    const auto &p = a->cloud->points[i], &q = b->cloud->points[i], &r = ideal->cloud->points[i];
    same += (p.z == q.z || (std::isnan(p.z) && std::isnan(q.z))) && p.rgba == q.rgba;
    differ += std::isfinite(p.z) && std::isfinite(r.z) && p.z != r.z;
  }
  CHECK(same == a->cloud->size());
  CHECK(differ > a->cloud->size() / 2);
}

TEST_CASE("without a simulated world the source renders a world spec, or says what it needs") {
  TestEnvironment env;  // no world service
  auto lib = sortcell::conformance::open_library(SORTCELL_TEST_PLUGIN);
  auto created = lib->create<SceneSource>();
  REQUIRE(created.ok());
  auto params = sortcell::conformance::check_params(*lib, "{}");
  REQUIRE(params.ok());
  auto status = (*created)->configure(env.context(), params.params);
  REQUIRE_FALSE(status.ok());
  CHECK(status.message().find("world") != std::string::npos);

  const fs::path spec = env.root() / "world.yaml";
  std::ofstream(spec) << "seed: 4\nobjects:\n  - {name: orange, count: 2}\n  - {name: carambola}\n";
  auto source = open_source(env, "{world: '" + spec.string() + "'}");
  auto frame = source->grab();
  REQUIRE(frame.ok());
  CHECK(frame->origin.find("world spec") != std::string::npos);
}
