#include <doctest/doctest.h>

#include "sortcell/scene/world.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::TempDir;
using scene_test::write_text;

namespace {

CellGeometry cell() {
  CellGeometry g;
  g.slots = {{"left", {0.35, 0.65, 0}}, {"right", {0.35, -0.65, 0}}, {"back", {-0.45, 0, 0}}};
  return g;
}

WorldObject object(const std::string& name, double x, double y) {
  WorldObject o;
  o.name = name;
  o.colour = "red";
  o.model = "013_apple";
  o.pose = scene::pose_from_xyz_rpy(x, y, 0.0, 0, 0, 30);
  return o;
}

std::vector<WorldDestination> baskets() {
  return {{"basket", "left", {0.35, 0.65, 0}}, {"basket", "right", {0.35, -0.65, 0}}};
}

}  // namespace

TEST_CASE("world spec: counts, explicit poses, destinations and seed") {
  TempDir dir;
  write_text(dir / "w.yaml", R"(seed: 42
objects:
  - {name: apple, colour: red, size: big, count: 3}
  - {name: banana, pose: {x: 0.5, y: -0.1, yaw: 90}, scale: 1.1}
destinations:
  - {name: box, location: back}
  - {location: left}
)");
  auto spec = scene::read_world_spec(dir / "w.yaml");
  REQUIRE_MESSAGE(spec.ok(), spec.message());
  CHECK(spec->seed == 42u);
  REQUIRE(spec->objects.size() == 2);
  CHECK(spec->objects[0].count == 3);
  CHECK(spec->objects[0].size == "big");
  CHECK_FALSE(spec->objects[0].pose);
  REQUIRE(spec->objects[1].pose);
  CHECK(spec->objects[1].pose->translation().isApprox(Eigen::Vector3d(0.5, -0.1, 0)));
  CHECK((spec->objects[1].pose->linear() * Eigen::Vector3d::UnitX()).y() == doctest::Approx(1));
  CHECK(spec->objects[1].scale == 1.1);
  CHECK(spec->objects[1].line == 4);
  REQUIRE(spec->destinations.size() == 2);
  CHECK(spec->destinations[1].name == "basket");
  auto placed = scene::place_destinations(*spec, cell());
  REQUIRE_MESSAGE(placed.ok(), placed.message());
  CHECK((*placed)[0].position.x() == -0.45);

  write_text(dir / "default.yaml", "objects: [{name: lemon}]\n");
  auto def = scene::read_world_spec(dir / "default.yaml");
  REQUIRE(def.ok());
  CHECK(def->destinations.size() == 2);  // baskets left and right, as in the paper

  write_text(dir / "front.yaml", "destinations: [{name: tray, location: front}]\n");
  auto front = scene::read_world_spec(dir / "front.yaml");
  REQUIRE(front.ok());
  auto no_slot = scene::place_destinations(*front, cell());
  REQUIRE_FALSE(no_slot.ok());
  CHECK(no_slot.message().find("no 'front' slot for the tray (slots: left, right, back)") !=
        std::string::npos);
}

TEST_CASE("world spec: calibration boards") {
  TempDir dir;
  write_text(
      dir / "w.yaml",
      "objects: []\nboards:\n  - {rows: 7, cols: 10, square: 0.03, pose: {x: 0.5, yaw: 90}}\n"
      "  - {pose: {y: 0.1}}\n");
  auto spec = scene::read_world_spec(dir / "w.yaml");
  REQUIRE_MESSAGE(spec.ok(), spec.message());
  REQUIRE(spec->boards.size() == 2);
  CHECK(spec->boards[0].square == doctest::Approx(0.03));
  CHECK(spec->boards[0].pose.translation().x() == doctest::Approx(0.5));
  CHECK(spec->boards[0].pose.linear()(1, 0) == doctest::Approx(1.0));  // x axis turned to +y
  CHECK(spec->boards[1].rows == 7);                                    // defaults
  CHECK(spec->boards[1].cols == 10);
  CHECK(spec->boards[1].square == doctest::Approx(0.025));
}

TEST_CASE("world spec: errors carry file, line and column") {
  TempDir dir;
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"objects:\n  - {name: apple, count: 0}\n", ":2:26: error: count: expected an integer"},
      {"objects:\n  - {colour: red}\n", ":2:5: error: object: missing key 'name'"},
      {"objects:\n  - {name: apple, size: huge}\n", "size: expected big or small"},
      {"objects:\n  - {name: a, count: 2, pose: {x: 1}}\n", "either 'count' or 'pose'"},
      {"objects:\n  - {name: a, pose: {x: 1, w: 2}}\n", "pose: unknown key 'w'"},
      {"obj: []\n", ":1:1: error: world: unknown key 'obj'"},
      {"destinations:\n  - {location: left}\n  - {location: left}\n", "two containers"},
      {"", "the file is empty"},
      {"boards:\n  - {rows: 2, pose: {x: 0.5}}\n",
       ":2:12: error: rows: expected an integer from 3"},
      {"boards:\n  - {rows: 7, cols: 10}\n", "board: missing key 'pose'"},
      {"boards:\n  - {square: 0, pose: {}}\n", "square: expected 0.002 to 0.5"},
      {"boards: {rows: 7}\n", "boards: expected a list"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const auto path = dir / ("bad" + std::to_string(n++) + ".yaml");
    write_text(path, c.text);
    auto r = scene::read_world_spec(path);
    REQUIRE_FALSE(r.ok());
    CAPTURE(r.message());
    CHECK(r.message().rfind(path.string(), 0) == 0);
    CHECK(r.message().find(c.expect) != std::string::npos);
  }
}

TEST_CASE("sim world: grasp and release, persisted across reopen") {
  TempDir dir;
  {
    auto world = scene::SimWorld::open(dir.path(), cell());
    REQUIRE_MESSAGE(world.ok(), world.message());
    CHECK((*world)->empty());
    REQUIRE(
        (*world)->reset({object("apple", 0.5, 0.1), object("apple", 0.6, -0.2)}, baskets()).ok());
    CHECK((*world)->objects()[1].id == 2);
    const auto rev = (*world)->revision();

    auto miss = (*world)->grasp_at({0.3, 0.3, 0.15}, 0.02);
    REQUIRE_FALSE(miss.ok());
    CHECK(miss.message().find("nothing to grasp") != std::string::npos);

    auto id = (*world)->grasp_at({0.605, -0.198, 0.15}, 0.02);
    REQUIRE_MESSAGE(id.ok(), id.message());
    CHECK(*id == 2);
    CHECK((*world)->held() == 2);
    CHECK((*world)->revision() > rev);
    CHECK_FALSE((*world)->grasp_at({0.5, 0.1, 0.15}, 0.02).ok());  // hand full

    auto dropped = (*world)->release_at({0.36, 0.60, 0.3});
    REQUIRE_MESSAGE(dropped.ok(), dropped.message());
    CHECK(dropped->where == WorldObject::Where::Destination);
    CHECK(dropped->location == "left");
    CHECK_FALSE((*world)->release_at({0.36, 0.60, 0.3}).ok());  // nothing held

    REQUIRE((*world)->grasp_at({0.5, 0.1, 0.15}, 0.02).ok());  // held when the process "dies"
  }
  auto reopened = scene::SimWorld::open(dir.path(), cell());
  REQUIRE_MESSAGE(reopened.ok(), reopened.message());
  auto& w = **reopened;
  REQUIRE(w.objects().size() == 2);
  CHECK(w.held() == 1);
  CHECK(w.objects()[1].where == WorldObject::Where::Destination);
  CHECK(w.objects()[1].location == "left");
  CHECK(w.destinations().size() == 2);
  CHECK(w.on_table().empty());
  // After a crash the held object goes back where it was picked, rotation included.
  REQUIRE(w.restore_held().ok());
  CHECK_FALSE(w.held());
  REQUIRE(w.on_table().size() == 1);
  CHECK(w.on_table()[0].pose.isApprox(object("apple", 0.5, 0.1).pose, 1e-12));

  // Released away from any container: onto the table below the tool, same height and rotation.
  REQUIRE(w.grasp_at({0.5, 0.1, 0.15}, 0.02).ok());
  auto table = w.release_at({0.7, 0.0, 0.2});
  REQUIRE(table.ok());
  CHECK(table->where == WorldObject::Where::Table);
  CHECK(table->pose.translation().isApprox(Eigen::Vector3d(0.7, 0.0, 0.0)));
  CHECK(table->pose.linear().isApprox(object("apple", 0, 0).pose.linear()));
  auto again = scene::SimWorld::open(dir.path(), cell());
  REQUIRE(again.ok());
  CHECK((*again)->revision() == w.revision());
  CHECK((*again)->objects()[0].pose.translation().isApprox(Eigen::Vector3d(0.7, 0.0, 0.0)));
}

TEST_CASE("sim world: the gripper closes around the box centre, not the mesh origin") {
  TempDir dir;
  WorldObject pear = object("pear", 0.5, 0.0);
  pear.pose = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0));
  pear.box_centre = {0.05, 0.0, 0.03};  // a scanned mesh whose origin is off its middle
  pear.scale = 0.8;
  {
    auto world = scene::SimWorld::open(dir.path(), cell());
    REQUIRE(world.ok());
    REQUIRE((*world)->reset({pear}, baskets()).ok());
  }
  auto world = scene::SimWorld::open(dir.path(), cell());  // box_centre saved and read back
  REQUIRE(world.ok());
  auto& w = **world;
  CHECK(w.objects()[0].centre().isApprox(Eigen::Vector3d(0.54, 0.0, 0.024)));
  auto at_origin = w.grasp_at({0.5, 0.0, 0.1}, 0.03);
  REQUIRE_FALSE(at_origin.ok());
  CHECK(at_origin.message().find("is 0.040 m away") != std::string::npos);
  REQUIRE(w.grasp_at({0.54, 0.01, 0.1}, 0.03).ok());
  auto down = w.release_at({0.70, 0.20, 0.2});
  REQUIRE(down.ok());
  CHECK(down->centre().head<2>().isApprox(Eigen::Vector2d(0.70, 0.20)));
}

TEST_CASE("sim world: a corrupt state file is reported and kept aside, never replaced") {
  TempDir dir;
  write_text(dir / "world.yaml", "version: 1\nobjects: [{id: 1, name: apple, where: flying");
  auto first = scene::SimWorld::open(dir.path(), cell());
  REQUIRE_FALSE(first.ok());
  CAPTURE(first.message());
  CHECK(first.message().find((dir / "world.yaml").string()) == 0);
  CHECK(first.message().find("world.yaml.corrupt-1") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "world.yaml.corrupt-1"));
  CHECK_FALSE(std::filesystem::exists(dir / "world.yaml"));

  write_text(dir / "world.yaml", "version: 99\n");
  auto second = scene::SimWorld::open(dir.path(), cell());
  REQUIRE_FALSE(second.ok());
  CHECK(second.message().find("version 99 is not supported") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "world.yaml.corrupt-2"));
  CHECK(scene_test::read_text(dir / "world.yaml.corrupt-1").find("flying") != std::string::npos);

  auto fresh = scene::SimWorld::open(dir.path(), cell());
  REQUIRE(fresh.ok());
  CHECK((*fresh)->empty());
}
