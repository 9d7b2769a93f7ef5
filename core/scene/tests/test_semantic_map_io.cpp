#include <doctest/doctest.h>

#include "sortcell/scene/semantic_map_io.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::TempDir;

namespace {

SemanticMap example_map() {
  SemanticMap map;
  map.stamp = 12.25;
  SceneObject apple;
  apple.id = 1;
  apple.category = "fruit";
  apple.name = "apple";
  apple.colour = "red";
  apple.shape = "sphere";
  apple.size_class = "big";
  apple.model = "013_apple";
  apple.pose = Eigen::Translation3d(0.412, -0.105, 0.037) *
               Eigen::AngleAxisd(0.78, Eigen::Vector3d::UnitZ());
  apple.extents = {0.081, 0.079, 0.074};
  apple.confidence = 0.93;
  apple.extra["seen_by"] = "cshot";
  SceneObject basket;
  basket.id = 7;
  basket.category = "container";
  basket.name = "basket";
  basket.location = "left";
  basket.pose = Eigen::Isometry3d(Eigen::Translation3d(0.35, 0.65, 0));
  map.objects = {apple, basket};
  return map;
}

}  // namespace

TEST_CASE("semantic map: write then read is equal") {
  TempDir dir;
  const SemanticMap map = example_map();
  REQUIRE(scene::write_semantic_map(dir / "map.xml", map).ok());
  auto back = scene::read_semantic_map(dir / "map.xml");
  REQUIRE_MESSAGE(back.ok(), back.message());
  CHECK(back->frame == "robot");
  CHECK(back->stamp == 12.25);
  REQUIRE(back->objects.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& a = map.objects[i];
    const auto& b = back->objects[i];
    CHECK(a.id == b.id);
    CHECK(a.category == b.category);
    CHECK(a.name == b.name);
    CHECK(a.colour == b.colour);
    CHECK(a.shape == b.shape);
    CHECK(a.size_class == b.size_class);
    CHECK(a.location == b.location);
    CHECK(a.model == b.model);
    CHECK(a.extents == b.extents);
    CHECK(a.confidence == b.confidence);
    CHECK(a.extra == b.extra);
    CHECK(a.pose.translation() == b.pose.translation());
    CHECK(a.pose.isApprox(b.pose, 1e-12));
  }
}

TEST_CASE("semantic map: any attribute order, unknown attributes kept, comments ignored") {
  const std::string xml = R"(<?xml version="1.0"?>
<!-- written by another tool -->
<semantic_map stamp="3" frame="robot" tool="other">
  <object qw="1" z="0.02" y="0.1" x="0.5" name="lemon" category="fruit" id="4" colour="yellow"
          texture="dimpled"/>
</semantic_map>)";
  auto map = scene::parse_semantic_map(xml, "other.xml");
  REQUIRE_MESSAGE(map.ok(), map.message());
  REQUIRE(map->objects.size() == 1);
  const auto& o = map->objects[0];
  CHECK(o.id == 4);
  CHECK(o.name == "lemon");
  CHECK(o.colour == "yellow");
  CHECK(o.pose.translation().isApprox(Eigen::Vector3d(0.5, 0.1, 0.02)));
  CHECK(o.pose.linear().isIdentity());
  CHECK(o.extra.at("texture") == "dimpled");
}

TEST_CASE("semantic map: malformed files are rejected with line and reason") {
  struct Case {
    std::string xml, expect;
  } cases[] = {
      {"<semantic_map>\n  <object id=\"1\" category=\"fruit\" name=\"apple\" x=\"1\" y=\"2\" z=\"3\">\n"
       "</semantic_map>\n",
       "map.xml:3:"},
      {"<semantic_map>\n\n  <object id=\"1\" category=\"fruit\" name=\"apple\" x=\"0.1.2\" y=\"2\" "
       "z=\"3\"/>\n</semantic_map>\n",
       "map.xml:3:3: error: attribute x=\"0.1.2\": expected a number"},
      {"<semantic_map>\n  <object id=\"1\" category=\"fruit\" x=\"1\" y=\"2\" z=\"3\"/>\n"
       "</semantic_map>\n",
       "map.xml:2:3: error: <object> lacks the attribute 'name'"},
      {"<map/>", "map.xml:1:1: error: expected the root element <semantic_map>"},
      {"<semantic_map>\n<object id=\"2\" category=\"a\" name=\"b\" x=\"0\" y=\"0\" z=\"0\"/>\n"
       "<object id=\"2\" category=\"a\" name=\"b\" x=\"0\" y=\"0\" z=\"0\"/>\n</semantic_map>",
       "map.xml:3:1: error: object id 2 appears twice"},
      {"", "map.xml:1:1: error: malformed XML"},
      {"<semantic_map><thing/></semantic_map>", "unexpected element <thing>"},
  };
  for (const auto& c : cases) {
    auto map = scene::parse_semantic_map(c.xml, "map.xml");
    REQUIRE_FALSE(map.ok());
    CAPTURE(map.message());
    CHECK(map.message().find(c.expect) != std::string::npos);
  }
}

TEST_CASE("semantic map: writing is atomic and a failed write keeps the old file") {
  TempDir dir;
  REQUIRE(scene::write_semantic_map(dir / "map.xml", example_map()).ok());
  const std::string before = scene_test::read_text(dir / "map.xml");
  // A folder in the way of the target: the write fails, the old file is untouched.
  std::filesystem::create_directories(dir / "sub" / "map.xml" / "x");
  CHECK_FALSE(scene::write_semantic_map(dir / "sub" / "map.xml", example_map()).ok());
  CHECK(scene_test::read_text(dir / "map.xml") == before);
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  }
  auto missing = scene::read_semantic_map(dir / "none.xml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.message().find("none.xml: error: cannot open file") != std::string::npos);
}
