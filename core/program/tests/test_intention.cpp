#include <doctest/doctest.h>

#include "sortcell/kinematics/arm.hpp"
#include "sortcell/program/intention.hpp"

using namespace sortcell;
using sortcell::program::interpret;

namespace {

const Kinematics& arm() {
  static auto loaded = kinematics::load_arm(SORTCELL_ARM_URDF);
  REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? "" : loaded.message()));
  return **loaded;
}

CellGeometry cell() {
  CellGeometry g;
  g.slots = {{"left", {0.35, 0.65, 0.0}}, {"right", {0.35, -0.65, 0.0}}};
  return g;
}

SceneObject fruit(int id, std::string name, std::string colour, Eigen::Vector3d at,
                  Eigen::Vector3d extents, double yaw = 0.0) {
  SceneObject o;
  o.id = id, o.category = "fruit", o.name = std::move(name), o.colour = std::move(colour);
  o.pose = Eigen::Translation3d(at) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  o.extents = extents;
  return o;
}

SceneObject basket(int id, const std::string& location, Eigen::Vector3d at) {
  SceneObject b;
  b.id = id, b.category = "container", b.name = "basket", b.location = location;
  b.pose = Eigen::Isometry3d(Eigen::Translation3d(at));
  b.extents = {0.30, 0.20, 0.12};
  return b;
}

Coverage covering(std::vector<int> ids, SceneObject destination) {
  Coverage c;
  c.rule.id = 1;
  c.object_ids = std::move(ids);
  c.destination = std::move(destination);
  return c;
}

}  // namespace

TEST_CASE("passing points of a pick-and-place follow the object's size and the container") {
  SemanticMap map;
  map.objects = {fruit(1, "apple", "red", {0.45, -0.10, 0.037}, {0.08, 0.08, 0.074}),
                 fruit(2, "apple", "green", {0.60, 0.20, 0.037}, {0.08, 0.08, 0.074}),
                 basket(7, "left", {0.35, 0.65, 0.06})};
  auto in = interpret({covering({1, 2}, map.objects[2])}, map, cell(), arm());
  REQUIRE_MESSAGE(in.ok(), (in.ok() ? "" : in.message()));
  REQUIRE(in->tasks.size() == 2);
  const auto& t = in->tasks[0];
  CHECK(t.object_id == 1);
  CHECK(t.label == "red apple");
  CHECK(t.destination == "left basket");
  // Fingers reach 37 mm (half the apple's height) below its top: the centre.
  CHECK(t.grasp.isApprox(Eigen::Vector3d(0.45, -0.10, 0.037), 1e-9));
  CHECK(t.approach.isApprox(t.grasp + Eigen::Vector3d(0, 0, 0.10), 1e-9));
  // Released with its bottom 30 mm above the rim (0.06 + 0.06), entered from 100 mm above.
  CHECK(t.place.z() == doctest::Approx(0.12 + 0.03 + 0.037));
  CHECK(t.place.head<2>().isApprox(Eigen::Vector2d(0.35, 0.65)));
  CHECK(t.place_above.z() == doctest::Approx(t.place.z() + 0.10));
  CHECK(in->safe_height == doctest::Approx(0.30));
  CHECK(in->home.isApprox(cell().home));
}

TEST_CASE("a long object is grasped across; a flat one not below the table clearance") {
  SemanticMap map;
  map.objects = {fruit(3, "banana", "yellow", {0.55, 0.0, 0.018}, {0.19, 0.04, 0.036}, 0.5),
                 fruit(4, "plum", "", {0.40, 0.3, 0.005}, {0.03, 0.03, 0.01}),
                 basket(8, "right", {0.35, -0.65, 0.06})};
  auto in = interpret({covering({3, 4}, map.objects[2])}, map, cell(), arm());
  REQUIRE_MESSAGE(in.ok(), (in.ok() ? "" : in.message()));
  CHECK(in->tasks[0].yaw == doctest::Approx(0.5));
  CHECK(in->tasks[1].grasp.z() == doctest::Approx(0.01));
}

TEST_CASE("unreachable destinations and objects are reported in words") {
  SemanticMap map;
  map.objects = {fruit(1, "apple", "red", {0.45, -0.10, 0.037}, {0.08, 0.08, 0.074}),
                 basket(7, "left", {1.60, 0.60, 0.10})};
  auto far = interpret({covering({1}, map.objects[1])}, map, cell(), arm());
  REQUIRE_FALSE(far.ok());
  CHECK(far.message() == "the left basket at (1.60, 0.60, 0.10) is out of reach");

  map.objects[0].pose.translation() = Eigen::Vector3d(1.9, 0.0, 0.04);
  map.objects[1].pose.translation() = Eigen::Vector3d(0.35, 0.65, 0.06);
  auto apple = interpret({covering({1}, map.objects[1])}, map, cell(), arm());
  REQUIRE_FALSE(apple.ok());
  CHECK(apple.message() == "the red apple at (1.90, 0.00, 0.04) is out of reach");

  auto missing = interpret({covering({42}, map.objects[1])}, map, cell(), arm());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.message().find("object 42, which is not in the map") != std::string::npos);

  map.objects[0] = fruit(1, "melon", "", {0.5, 0, 0.1}, {0.25, 0.25, 0.2});
  auto wide = interpret({covering({1}, map.objects[1])}, map, cell(), arm());
  REQUIRE_FALSE(wide.ok());
  CHECK(wide.message().find("is 250 mm wide; the gripper opens to 140 mm") != std::string::npos);
}

TEST_CASE("a fruit inside a destination's box is left out, said why, and the rest still sorts") {
  // The default cell's front slot (0.95, 0, 0): its 0.30 m box reaches over the table's edge.
  CellGeometry g = cell();
  g.slots.push_back({"front", {0.95, 0.0, 0.0}});
  SemanticMap map;
  map.objects = {fruit(1, "apple", "red", {0.80, 0.09, 0.037}, {0.08, 0.08, 0.074}),
                 fruit(2, "apple", "red", {0.50, 0.10, 0.037}, {0.08, 0.08, 0.074}),
                 fruit(3, "plum", "", {0.81, 0.30, 0.02}, {0.04, 0.04, 0.04}),
                 basket(7, "left", {0.35, 0.65, 0.06})};
  auto in = interpret({covering({1}, map.objects[3])}, map, g, arm());
  REQUIRE_FALSE(in.ok());
  CHECK(in.message() ==
        "the red apple at (0.80, 0.09, 0.04) is within 1 cm of the front destination's walls (a "
        "0.30 m square around (0.95, 0.00, 0.00), cell.limits): the gripper cannot reach down to "
        "it");
  // 5 mm outside the box is still too close (the arm's path is not a perfect line).
  map.objects[0].pose.translation().x() = 0.795;
  CHECK_FALSE(interpret({covering({1}, map.objects[3])}, map, g, arm()).ok());
  map.objects[0].pose.translation().x() = 0.80;
  // Beside the box (|y| > 0.16), and with a smaller box, the same spot is fine.
  CHECK(interpret({covering({3}, map.objects[3])}, map, g, arm()).ok());
  program::MotionLimits small;
  small.destination_size = 0.2;
  CHECK(interpret({covering({1}, map.objects[3])}, map, g, arm(), {}, small).ok());

  auto run = program::runnable({covering({1, 2, 3}, map.objects[3])}, map, g, arm());
  REQUIRE(run.coverage.size() == 1);
  CHECK(run.coverage[0].object_ids == std::vector<int>{2, 3});
  CHECK(run.left_out == std::vector<int>{1});
  REQUIRE(run.reasons.size() == 1);
  CHECK(run.reasons[0].find("the red apple at (0.80, 0.09, 0.04)") == 0);
  CHECK(run.dropped_rules.empty());

  // A rule whose only object cannot be sorted stays; one whose destination cannot be
  // reached is dropped, said once, and its objects are not blamed.
  auto none = program::runnable({covering({1}, map.objects[3])}, map, g, arm());
  CHECK(none.coverage.empty());
  CHECK(none.left_out == std::vector<int>{1});
  CHECK(none.dropped_rules.empty());
  map.objects[3].pose.translation() = Eigen::Vector3d(1.60, 0.60, 0.10);
  auto far = program::runnable({covering({2, 3}, map.objects[3])}, map, g, arm());
  CHECK(far.reasons ==
        std::vector<std::string>{"the left basket at (1.60, 0.60, 0.10) is out of reach"});
  CHECK(far.dropped_rules == std::vector<int>{1});
  CHECK(far.left_out.empty());
}

TEST_CASE("a destination without a pose in the map stands in its cell slot") {
  SemanticMap map;
  map.objects = {fruit(1, "apple", "red", {0.45, -0.10, 0.037}, {0.08, 0.08, 0.074})};
  SceneObject slot_only;
  slot_only.name = "basket", slot_only.location = "right";
  auto in = interpret({covering({1}, slot_only)}, map, cell(), arm());
  REQUIRE_MESSAGE(in.ok(), (in.ok() ? "" : in.message()));
  CHECK(in->tasks[0].place.head<2>().isApprox(Eigen::Vector2d(0.35, -0.65)));
  CHECK(in->tasks[0].place.z() == doctest::Approx(0.10 + 0.03 + 0.037));
  slot_only.location = "under the table";
  CHECK_FALSE(interpret({covering({1}, slot_only)}, map, cell(), arm()).ok());
}

TEST_CASE("programming options are read with positions of their problems") {
  auto ok = program::read_intention_options(YAML::Load("{approach_distance: 0.08, speed: 0.3}"),
                                            "c.yaml");
  REQUIRE(ok.ok());
  CHECK(ok->approach_distance == 0.08);
  CHECK(ok->speed == 0.3);
  auto bad =
      program::read_intention_options(YAML::Load("approach_distance: 9\nspeeed: 0.3\n"), "c.yaml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find(
            "c.yaml:1:20: error: approach_distance: expected a number from 0.01 to 0.5") !=
        std::string::npos);
  CHECK(bad.message().find("c.yaml:2:1: error: unknown programming option 'speeed'") !=
        std::string::npos);
  CHECK(program::read_intention_options(YAML::Node(), "c.yaml").ok());
}
