#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "sortcell/render/catalogue.hpp"
#include "sortcell/render/procedural.hpp"
#include "sortcell/render/rasteriser.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/cloud_io.hpp"

namespace fs = std::filesystem;
using namespace sortcell;
using namespace sortcell::render;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() /
           ("sortcell_render_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const ModelCatalogue& catalogue() {
  static auto cat = ModelCatalogue::open_default();
  REQUIRE_MESSAGE(cat.ok(), (cat.ok() ? "" : cat.message()));
  return **cat;
}

Eigen::Vector3d to_robot(const Camera& camera, const pcl::PointXYZRGBA& p) {
  return camera.T_robot_camera * Eigen::Vector3d(p.x, p.y, p.z);
}

}  // namespace

TEST_CASE("random numbers are reproducible and distributed as declared") {
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    CHECK(x == b.next());
    differs |= x != c.next();
  }
  CHECK(differs);
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double v = a.normal();
    sum += v;
    sq += v * v;
  }
  CHECK(std::abs(sum / n) < 0.03);
  CHECK(std::abs(sq / n - 1.0) < 0.05);
}

TEST_CASE("PLY meshes round-trip and bad files are named") {
  TempDir tmp;
  Mesh box = make_box({0.1f, 0.2f, 0.3f}, {0.2f, 0.4f, 0.6f});
  REQUIRE(write_ply(tmp.path / "box.ply", box).ok());
  auto back = read_ply(tmp.path / "box.ply");
  REQUIRE(back.ok());
  CHECK(back->faces.size() == box.faces.size());
  CHECK(back->bounds().sizes().isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f), 1e-5f));
  CHECK(std::abs(back->colours[0].y() - 0.4f) < 0.003f);

  const std::string text = slurp(tmp.path / "box.ply");
  std::ofstream(tmp.path / "cut.ply") << text.substr(0, text.size() / 2);
  auto cut = read_ply(tmp.path / "cut.ply");
  REQUIRE_FALSE(cut.ok());
  CHECK(cut.message().find("cut.ply") != std::string::npos);
  CHECK(cut.message().find("truncated") != std::string::npos);

  std::ofstream(tmp.path / "not.ply") << "solid ascii stl\n";
  auto wrong = read_ply(tmp.path / "not.ply");
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.message().find("not.ply:1") != std::string::npos);
  CHECK_FALSE(read_ply(tmp.path / "missing.ply").ok());
}

TEST_CASE("the bundled catalogue holds the fruit, the green apple and distractors") {
  const auto& cat = catalogue();
  CHECK(cat.resolve("apple", "green").ok());
  CHECK(*cat.resolve("apple", "green") == "013_apple_green");
  CHECK(*cat.resolve("apple", "") == "013_apple");
  CHECK(*cat.resolve("carambola", "") == "carambola");
  CHECK(*cat.resolve("can", "orange") == "distractor_can");
  auto bad = cat.resolve("durian", "");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("known:") != std::string::npos);
  // The YCB apple is about 7.5 cm across; the bundled copy keeps its size within a mm.
  auto box = cat.box("013_apple");
  REQUIRE(box.ok());
  CHECK(std::abs(box->sizes().maxCoeff() - 0.0754f) < 0.001f);
}

TEST_CASE("a noise-free frame is exact: a box top seen from above") {
  auto mesh = std::make_shared<Mesh>(make_box({0.2f, 0.2f, 0.1f}, {0.5f, 0.5f, 0.5f}));
  const Camera camera = look_at_camera({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0});
  Instance box{mesh, Eigen::Isometry3d::Identity(), 1.0, 5};
  RenderOptions options;
  options.noise.enabled = false;
  const Rendering r = render::render({box}, camera, options);
  REQUIRE(r.cloud->width == 640);
  REQUIRE(r.cloud->height == 480);
  const auto& centre = r.cloud->at(320, 240);
  CHECK(r.labels[240 * 640 + 320] == 5);
  CHECK(std::abs(to_robot(camera, centre).z() - 0.1) < 1e-4);
  // The box spans 0.2 m at 0.9 m: 0.2 * 525 / 0.9 = 117 px.
  int seen = 0;
  for (int u = 0; u < 640; ++u) seen += r.labels[240 * 640 + u] == 5;
  CHECK(std::abs(seen - 117) <= 2);
  CHECK(std::isnan(r.cloud->at(0, 0).z));  // nothing behind the box
}

TEST_CASE("axial noise and disparity steps follow the Kinect v1 model") {
  auto plane = std::make_shared<Mesh>(make_table({-2.0f, -2.0f}, {2.0f, 2.0f}, {0.5f, 0.5f, 0.5f}));
  const Camera camera = look_at_camera({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0});
  const Rendering r = render::render({{plane, Eigen::Isometry3d::Identity(), 1.0, 0}}, camera, {});
  double sum = 0, sq = 0;
  int n = 0;
  std::set<float> levels;
  for (const auto& p : r.cloud->points) {
    if (!std::isfinite(p.z)) continue;
    sum += p.z - 1.0;
    sq += (p.z - 1.0) * (p.z - 1.0);
    levels.insert(p.z);
    ++n;
  }
  REQUIRE(n > 300000);  // a flat plane has no depth edges to drop
  const double sigma_axial = 0.0012 + 0.0019 * 0.36;
  const double step = 1.0 / (525.0 * 0.075 * 8.0);  // z^2 / (f b) per 1/8 px at 1 m
  const double expected = std::sqrt(sigma_axial * sigma_axial + step * step / 12.0);
  CHECK(std::abs(std::sqrt(sq / n) - expected) < 0.2 * expected);
  CHECK(std::abs(sum / n) < 0.0005);
  CHECK(levels.size() < 40);  // quantised: a few disparity levels, not a continuum
}

TEST_CASE("a rendered scene moved into the robot frame lies on the table and the objects") {
  auto spec = dataset_spec("C", 3, catalogue());
  REQUIRE(spec.ok());
  auto s = synthesise(*spec, default_cell(), 3, catalogue(), dataset_placement("C"), {});
  REQUIRE_MESSAGE(s.ok(), (s.ok() ? "" : s.message()));
  REQUIRE(s->truth.objects.size() == 5 + 2);
  // Re-render noise-free to know which pixel saw what; the noisy cloud has the same view.
  auto instances = world_instances(s->objects, s->destinations, default_cell(), catalogue());
  REQUIRE(instances.ok());
  RenderOptions options;
  options.seed = 3 ^ 0x9e3779b97f4a7c15ULL;  // the noise stream synthesise() uses
  const Rendering r = render::render(*instances, s->camera, options);
  std::size_t table = 0, table_ok = 0, object = 0, object_ok = 0, invalid = 0, surfaces = 0;
  std::size_t same = 0, finite = 0;
  std::map<int, int> pixels;
  for (std::size_t i = 0; i < r.cloud->size(); ++i) {
    surfaces += std::isfinite(r.depth[i]);
    const auto& p = r.cloud->points[i];
    if (!std::isfinite(p.z)) {
      invalid += std::isfinite(r.depth[i]);
      continue;
    }
    same += p.x == s->cloud->points[i].x;  // the same frame as synthesise() made
    ++finite;
    const Eigen::Vector3d q = to_robot(s->camera, p);
    const double z = p.z, tol = 3 * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) + z * z / 39.375 / 8;
    if (r.labels[i] == 0) {
      ++table;
      table_ok += std::abs(q.z()) < tol + 0.003;
    } else if (r.labels[i] > 0 && r.labels[i] < 1000) {
      ++object;
      ++pixels[r.labels[i]];
      for (const auto& o : s->truth.objects) {
        if (o.id != r.labels[i]) continue;
        // Inside the object's box (its own frame), widened by the noise and a pixel's jitter.
        const Eigen::Vector3d local = o.pose.inverse() * q;
        const Eigen::Vector3d half = 0.5 * o.extents + Eigen::Vector3d::Constant(tol + 0.006);
        object_ok += (local.cwiseAbs().array() <= half.array()).all();
      }
    }
  }
  CHECK(same == finite);
  MESSAGE("table ", table_ok, "/", table, ", objects ", object_ok, "/", object, ", dropped ",
          invalid, "/", surfaces);
  CHECK(table > 100000);
  CHECK(static_cast<double>(table_ok) / table > 0.995);
  CHECK(object > 2000);
  CHECK(static_cast<double>(object_ok) / object > 0.98);
  CHECK(pixels.size() == 5);  // every fruit is seen
  const double dropped = static_cast<double>(invalid) / surfaces;
  CHECK(dropped > 0.001);  // some pixels at depth edges return nothing ...
  CHECK(dropped < 0.03);   // ... but few
}

TEST_CASE("the same seed gives byte-identical files, another seed another scene") {
  TempDir tmp;
  for (const char* dir : {"a", "b", "c"}) {
    const std::uint64_t seed = std::string(dir) == "c" ? 12 : 11;
    auto spec = dataset_spec("B", seed, catalogue());
    REQUIRE(spec.ok());
    auto s = synthesise(*spec, default_cell(), seed, catalogue(), dataset_placement("B"), {});
    REQUIRE(s.ok());
    REQUIRE(write_scene(tmp.path / dir, *s).ok());
  }
  for (const char* file : {"scene.pcd", "truth.xml", "camera.yaml"}) {
    CHECK(slurp(tmp.path / "a" / file) == slurp(tmp.path / "b" / file));
  }
  CHECK(slurp(tmp.path / "a" / "scene.pcd") != slurp(tmp.path / "c" / "scene.pcd"));
  auto cloud = scene::load_cloud(tmp.path / "a" / "scene.pcd");
  REQUIRE(cloud.ok());
  CHECK((*cloud)->width == 640);
  CHECK((*cloud)->height == 480);
}

TEST_CASE("the hard set mixes apples, piles fruit up and reports distractors as unknown") {
  auto spec = dataset_spec("H", 5, catalogue());
  REQUIRE(spec.ok());
  auto s = synthesise(*spec, default_cell(), 5, catalogue(), dataset_placement("H"), {});
  REQUIRE_MESSAGE(s.ok(), (s.ok() ? "" : s.message()));
  int fruit = 0, distractors = 0, red = 0, green = 0, containers = 0, lifted = 0;
  for (const auto& o : s->truth.objects) {
    if (o.category == "fruit") {
      ++fruit;
      red += o.name == "apple" && o.colour == "red";
      green += o.name == "apple" && o.colour == "green";
      // Resting on another fruit: the box centre well above half its height.
      lifted += o.pose.translation().z() > 0.5 * o.extents.z() + 0.02;
    } else if (o.category == "distractor") {
      ++distractors;
      CHECK(o.name == "unknown");
    } else if (o.category == "container") {
      ++containers;
      CHECK_FALSE(o.location.empty());
    }
  }
  CHECK(fruit >= 10);
  CHECK(fruit <= 15);
  CHECK(distractors >= 2);
  CHECK(distractors <= 4);
  CHECK(red >= 1);
  CHECK(green >= 1);
  CHECK(containers == 2);
  CHECK(lifted >= 1);
}

TEST_CASE("the truth says how much of each object the camera sees") {
  const CellGeometry cell = default_cell();
  auto apple = catalogue().mesh("013_apple", "red");
  REQUIRE(apple.ok());
  std::vector<Instance> scene(4);
  scene[0].mesh =
      std::make_shared<Mesh>(make_table({-2.0f, -2.0f}, {2.0f, 2.0f}, {0.7f, 0.66f, 0.58f}, 0.05f));
  scene[1].mesh = scene[2].mesh = *apple;
  scene[1].pose.translation() = Eigen::Vector3d(0.55, -0.15, 0.0);  // in the open
  scene[2].pose.translation() = Eigen::Vector3d(0.55, 0.15, 0.0);   // under a board
  scene[3].mesh =
      std::make_shared<Mesh>(make_table({0.30f, 0.02f}, {0.80f, 0.40f}, {0.2f, 0.2f, 0.8f}, 0.05f));
  scene[3].pose.translation() = Eigen::Vector3d(0, 0, 0.15);
  SemanticMap truth;
  for (int i = 0; i < 4; ++i) {
    scene[i].label = i;
    if (i == 0) continue;
    SceneObject o;
    o.id = i;
    o.category = i == 3 ? "container" : "fruit";  // containers are not marked
    truth.objects.push_back(o);
  }
  const RenderOptions options;
  mark_visible(truth, scene, render::render(scene, cell.camera, options), cell.camera, options);
  const auto visible = [&](int k) { return std::stod(truth.objects[k].extra.at("visible")); };
  CHECK(visible(0) > 0.9);
  CHECK(visible(0) <= 1.0);
  CHECK(visible(1) == 0.0);
  CHECK(truth.objects[2].extra.count("visible") == 0);

  scene.pop_back();  // the board lifted away: the second apple is in the open too
  mark_visible(truth, scene, render::render(scene, cell.camera, options), cell.camera, options);
  CHECK(visible(1) > 0.9);
}

TEST_CASE("objects of the easy sets stand apart on the work area") {
  const CellGeometry cell = default_cell();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto spec = dataset_spec("D", seed, catalogue());
    REQUIRE(spec.ok());
    auto objects = place_objects(*spec, cell, seed, catalogue(), dataset_placement("D"));
    REQUIRE(objects.ok());
    REQUIRE(objects->size() == 7);
    const SemanticMap truth = truth_map(*objects, {}, catalogue());
    for (std::size_t i = 0; i < truth.objects.size(); ++i) {
      const auto& a = truth.objects[i];
      const Eigen::Vector3d c = a.pose.translation();
      CHECK(c.x() > cell.table_min.x());
      CHECK(c.x() < cell.table_max.x());
      CHECK(std::abs(c.y()) < cell.table_max.y());
      for (std::size_t j = i + 1; j < truth.objects.size(); ++j) {
        const auto& b = truth.objects[j];
        const double da = 0.5 * a.extents.head<2>().minCoeff(),
                     db = 0.5 * b.extents.head<2>().minCoeff();
        CHECK((c.head<2>() - b.pose.translation().head<2>()).norm() > da + db);
      }
    }
  }
}

TEST_CASE("a world spec with an unknown object names the file and line") {
  scene::WorldSpec spec;
  spec.file = "spec.yaml";
  scene::WorldObjectSpec o;
  o.name = "durian";
  o.line = 4;
  spec.objects.push_back(o);
  auto placed = place_objects(spec, default_cell(), 1, catalogue(), {});
  REQUIRE_FALSE(placed.ok());
  CHECK(placed.message().find("spec.yaml:4") != std::string::npos);
  CHECK(placed.message().find("durian") != std::string::npos);
}

TEST_CASE("a rendered checkerboard shows its squares where the camera model puts them") {
  auto board = std::make_shared<Mesh>(make_checkerboard(6, 8, 0.03f));
  const Camera camera = look_at_camera({0.55, 0.0, 0.8}, {0.55, 0.0, 0.0});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.0, 0.0);
  RenderOptions options;
  options.noise.enabled = false;
  const Rendering r = render::render({{board, pose, 1.0, 1}}, camera, options);
  const Eigen::Isometry3d camera_from_robot = camera.T_robot_camera.inverse();
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 8; ++col) {
      const Eigen::Vector3d centre =
          camera_from_robot *
          (pose * Eigen::Vector3d(-0.12 + 0.03 * (col + 0.5), -0.09 + 0.03 * (row + 0.5), 0));
      const int u = static_cast<int>(std::lround(525.0 * centre.x() / centre.z() + 319.5));
      const int v = static_cast<int>(std::lround(525.0 * centre.y() / centre.z() + 239.5));
      const auto& p = r.cloud->at(u, v);
      CHECK(((row + col) % 2 == 0) == (p.r < 60));
    }
  }
}

TEST_CASE("model views circle the object and see it from every side") {
  auto views = render_model_views(catalogue(), "017_orange", "", 1.0, 4, 0.6, 40.0);
  REQUIRE(views.ok());
  REQUIRE(views->size() == 4);
  auto box = catalogue().box("017_orange");
  REQUIRE(box.ok());
  for (const auto& v : *views) {
    std::size_t on_object = 0;
    for (const auto& p : v.cloud->points) {
      if (!std::isfinite(p.z)) continue;
      const Eigen::Vector3d q = to_robot(v.camera, p);
      on_object += q.z() > 0.01 && box->cast<double>().exteriorDistance(q) < 0.01;
    }
    CHECK(on_object > 1000);
  }
  CHECK_FALSE(render_model_views(catalogue(), "no_such_model", "", 1.0, 2, 0.6, 40.0).ok());
}
