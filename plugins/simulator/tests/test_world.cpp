// The simulator with the real arm model (URDF + KDL) and the simulated world:
// closing the gripper over an object grasps it, opening over a basket drops it there.
#include <doctest/doctest.h>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/joint_bus.hpp"
#include "sortcell/kinematics/arm.hpp"
#include "sortcell/scene/world.hpp"

using namespace sortcell;
using namespace sortcell::conformance;

TEST_CASE("simulator + world: pick an apple and drop it into the left basket") {
  TestEnvironment env;
  auto arm = kinematics::load_arm(SORTCELL_ARM_URDF);
  REQUIRE_MESSAGE(arm.ok(), (arm.ok() ? "" : arm.message()));
  auto world = scene::SimWorld::open(env.root() / "world", env.cell());
  REQUIRE_MESSAGE(world.ok(), (world.ok() ? "" : world.message()));
  WorldObject apple;
  apple.id = 1;
  apple.name = "apple";
  apple.colour = "red";
  apple.pose.translation() = Eigen::Vector3d(0.55, 0.10, 0.0);
  WorldDestination left{"basket", "left", {0.35, 0.65, 0.0}};
  REQUIRE((*world)->reset({apple}, {left}).ok());
  env.context().kinematics = arm->get();
  env.context().world = world->get();

  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  auto bus = configured<JointBus>(*lib, env, "{gripper_time: 0.2}");
  REQUIRE(bus->enable().ok());
  const auto joints = (*arm)->joints();
  REQUIRE(bus->state()->positions.size() == joints.size());

  auto go = [&](const Eigen::Vector3d& p) {
    auto q = (*arm)->inverse(kinematics::tool_down(p), bus->state()->positions);
    REQUIRE_MESSAGE(q.ok(), (q.ok() ? "" : q.message()));
    auto moved = bus->move(*q, 0.0);
    REQUIRE_MESSAGE(moved.ok(), (moved.ok() ? "" : moved.message()));
  };
  // Closing far from the apple grasps nothing.
  go({0.55, -0.30, 0.15});
  REQUIRE(bus->gripper(true).ok());
  CHECK_FALSE(bus->state()->holding);
  REQUIRE(bus->gripper(false).ok());

  go({0.55, 0.10, 0.15});
  REQUIRE(bus->gripper(true).ok());
  CHECK(bus->state()->holding);
  CHECK((*world)->held() == 1);
  go({0.35, 0.65, 0.30});
  REQUIRE(bus->gripper(false).ok());
  CHECK_FALSE(bus->state()->holding);
  auto objects = (*world)->objects();
  REQUIRE(objects.size() == 1);
  CHECK(objects[0].where == WorldObject::Where::Destination);
  CHECK(objects[0].location == "left");
}
