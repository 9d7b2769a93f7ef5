#include <doctest/doctest.h>

#include "sortcell/scene/model_library.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::TempDir;
using scene_test::write_text;

namespace {

scene::ObjectModel cube_model(const std::string& id) {
  scene::ObjectModel m;
  m.id = id;
  m.category = "distractor";
  m.name = "box";
  m.colour = "blue";
  m.shape = "box";
  m.cloud = std::make_shared<Cloud>();
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      pcl::PointXYZRGBA p;
      p.x = 0.004f * i - 0.02f;
      p.y = 0.003f * j - 0.015f;
      p.z = (i + j) % 2 ? 0.0f : 0.05f;
      p.r = 10;
      p.g = 20;
      p.b = 250;
      m.cloud->push_back(p);
    }
  }
  std::tie(m.extents, m.box_centre) = scene::bounding_box(*m.cloud);
  m.size_classes = {{"big", 0.045, 0.2}, {"small", 0.01, 0.045}};
  m.extra = YAML::Node(YAML::NodeType::Map);
  m.extra["source"] = "unit test";
  return m;
}

}  // namespace

TEST_CASE("model library: write, load and find") {
  TempDir dir;
  auto a = cube_model("b_box");
  a.normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (std::size_t i = 0; i < a.cloud->size(); ++i) a.normals->push_back(pcl::Normal(0, 0, 1));
  REQUIRE(scene::write_model(a, dir / "b_box").ok());
  REQUIRE(scene::write_model(cube_model("a_box"), dir / "a_box").ok());
  std::filesystem::create_directories(dir / "not_a_model");

  auto lib = scene::load_model_library(dir.path());
  REQUIRE_MESSAGE(lib.ok(), lib.message());
  REQUIRE(lib->models.size() == 2);
  CHECK(lib->models[0].id == "a_box");  // sorted by folder name
  const auto* b = lib->find("b_box");
  REQUIRE(b);
  CHECK(b->name == "box");
  CHECK(b->shape == "box");
  CHECK(b->extents.isApprox(Eigen::Vector3d(0.04, 0.03, 0.05), 1e-6));
  CHECK(b->box_centre.isApprox(a.box_centre, 1e-6));
  CHECK(b->cloud->size() == a.cloud->size());
  CHECK((*b->cloud)[5].b == 250);
  REQUIRE(b->normals);
  CHECK((*b->normals)[3].normal_z == 1.0f);
  CHECK_FALSE(lib->models[0].normals);
  CHECK(b->extra["source"].as<std::string>() == "unit test");
  CHECK(b->size_class_of(0.05) == "big");
  CHECK(b->size_class_of(0.03) == "small");
  CHECK(b->size_class_of(0.5).empty());
  CHECK(lib->find("nothing") == nullptr);

  // library.yaml chooses and orders the models.
  write_text(dir / "library.yaml", "models: [b_box]\n");
  auto listed = scene::load_model_library(dir.path());
  REQUIRE(listed.ok());
  REQUIRE(listed->models.size() == 1);
  CHECK(listed->models[0].id == "b_box");
  write_text(dir / "library.yaml", "models: [b_box, c_box]\n");
  auto missing = scene::load_model_library(dir.path());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.message().find("library.yaml:1:17: error: no model folder 'c_box'") !=
        std::string::npos);
}

TEST_CASE("model library: bad model.yaml and missing clouds are reported") {
  TempDir dir;
  REQUIRE(scene::write_model(cube_model("m"), dir / "m").ok());
  write_text(dir / "m" / "model.yaml", "id: m\ncategory: fruit\nname: apple\nsymmetric: maybe\n");
  auto bad = scene::load_model(dir / "m");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("model.yaml:4:12: error: symmetric: expected true or false") !=
        std::string::npos);
  write_text(dir / "m" / "model.yaml",
             "id: m\ncategory: fruit\nname: apple\nsize_classes: {big: [0.1, 0.05]}\n");
  auto classes = scene::load_model(dir / "m");
  REQUIRE_FALSE(classes.ok());
  CAPTURE(classes.message());
  CHECK(classes.message().find(":4:21: error: size_classes big") != std::string::npos);
  write_text(dir / "m" / "model.yaml", "id: m\ncategory: fruit\nname: apple\n");
  std::filesystem::remove(dir / "m" / "cloud.pcd");
  auto no_cloud = scene::load_model(dir / "m");
  REQUIRE_FALSE(no_cloud.ok());
  CHECK(no_cloud.message().find("cloud.pcd: error: no such file") != std::string::npos);
  auto empty = scene::load_model_library(dir / "m");
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.message().find("holds no model") != std::string::npos);
}
