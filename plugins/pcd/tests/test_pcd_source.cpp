// The generic and SceneSource contracts, and the pcd source's own behaviour, on the real plugin.

#include <cmath>
#include <cstring>
#include <fstream>

#include "sortcell/conformance/helper_script.hpp"
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/scene_source_contract.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace {

namespace fs = std::filesystem;
using sortcell::Cloud;
using sortcell::Frame;
using sortcell::SceneSource;
using sortcell::conformance::run_helper_script;
using sortcell::conformance::TestEnvironment;

// A small organised frame: a plane 1 m in front of the camera, marked by `tag` in red.
Cloud small_frame(std::uint8_t tag, std::uint32_t w = 8, std::uint32_t h = 6) {
  Cloud c(w, h);
  for (std::uint32_t v = 0; v < h; ++v) {
    for (std::uint32_t u = 0; u < w; ++u) {
      auto& p = c.at(u, v);
      p.z = 1.0f;
      p.x = (static_cast<float>(u) - 3.5f) / 525.0f;
      p.y = (static_cast<float>(v) - 2.5f) / 525.0f;
      p.r = tag;
      p.g = 100;
      p.b = 50;
      p.a = 0;
    }
  }
  c.at(0, 0).z = c.at(0, 0).x = c.at(0, 0).y = std::numeric_limits<float>::quiet_NaN();
  c.is_dense = false;
  return c;
}

sortcell::Camera small_camera(double x) {
  sortcell::Camera camera;
  camera.intrinsics = {8, 6, 525, 525, 3.5, 2.5};
  camera.T_robot_camera =
      Eigen::Translation3d(x, 0, 0.75) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  return camera;
}

fs::path g_folder;  // written by prepare() for the contract suites

struct PcdTraits {
  using Interface = SceneSource;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static void prepare(TestEnvironment& env) {
    g_folder = env.root() / "frames";
    fs::create_directories(g_folder);
    REQUIRE(sortcell::scene::save_cloud_binary(g_folder / "a.pcd", small_frame(1)).ok());
    REQUIRE(sortcell::scene::save_cloud_binary(g_folder / "b.pcd", small_frame(2)).ok());
  }
  static std::string valid_params() { return "{path: '" + g_folder.string() + "'}"; }
  static std::string frame_params() { return valid_params(); }
  static std::vector<std::string> invalid_params() {
    return {
        "{path: '" + (g_folder / "nothing_here").string() + "'}",
        "{path: '" + g_folder.string() + "', camera: '" + (g_folder / "none.yaml").string() + "'}",
        "{path: '" + (g_folder / "seq_%03d.pcd").string() + "'}", "{}"};
  }
  static bool exercise(SceneSource& s, TestEnvironment&) { return s.grab().ok(); }
};

std::shared_ptr<SceneSource> open_source(TestEnvironment& env, const std::string& yaml) {
  auto lib = sortcell::conformance::open_library(SORTCELL_TEST_PLUGIN);
  return sortcell::conformance::configured<SceneSource>(*lib, env, yaml);
}

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, PcdTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_scene_source_contract, PcdTraits);

TEST_CASE("pcd: a numbered sequence in order, then a clear end; loop starts again") {
  TestEnvironment env;
  const fs::path dir = env.root() / "seq";
  for (int i = 1; i <= 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "scene_%03d.pcd", i);
    REQUIRE(
        sortcell::scene::save_cloud_binary(dir / name, small_frame(static_cast<std::uint8_t>(i)))
            .ok());
  }
  auto source = open_source(env, "{path: '" + (dir / "scene_%03d.pcd").string() + "'}");
  for (int i = 1; i <= 3; ++i) {
    auto f = source->grab();
    REQUIRE_MESSAGE(f.ok(), f.message());
    CHECK(f->cloud->at(3, 3).r == i);
    CHECK(f->cloud->at(3, 3).a == 255);  // alpha 0 in the file does not hide colour
    CHECK(f->cloud->width == 8);
    CHECK(f->cloud->height == 6);
  }
  auto end = source->grab();
  REQUIRE_FALSE(end.ok());
  CHECK(end.message().find("no more frames: all 3 frame(s) were delivered") != std::string::npos);

  auto looping =
      open_source(env, "{path: '" + (dir / "scene_%03d.pcd").string() + "', loop: true}");
  for (int i = 0; i < 4; ++i) REQUIRE(looping->grab().ok());
  CHECK(looping->grab()->cloud->at(3, 3).r == 2);  // 1 2 3 1 2
}

TEST_CASE("pcd: the camera comes from the parameter, else camera.yaml beside, else the cell") {
  TestEnvironment env;
  const fs::path dir = env.root() / "cams";
  REQUIRE(sortcell::scene::save_cloud_binary(dir / "s1" / "scene.pcd", small_frame(1)).ok());
  REQUIRE(sortcell::scene::save_cloud_binary(dir / "s2" / "scene.pcd", small_frame(2)).ok());
  REQUIRE(sortcell::scene::write_camera_yaml(dir / "s1" / "camera.yaml", small_camera(0.5)).ok());
  REQUIRE(sortcell::scene::write_camera_yaml(dir / "fixed.yaml", small_camera(0.9)).ok());
  env.cell().camera = small_camera(0.1);

  // A folder of scene folders (the dataset layout) is read in natural order.
  auto source = open_source(env, "{path: '" + dir.string() + "'}");
  auto first = source->grab();
  REQUIRE_MESSAGE(first.ok(), first.message());
  CHECK(first->origin == (dir / "s1" / "scene.pcd").string());
  CHECK(first->camera.T_robot_camera.translation().x() == 0.5);
  auto second = source->grab();
  REQUIRE(second.ok());
  CHECK(second->camera.T_robot_camera.translation().x() == 0.1);  // the cell's

  auto fixed = open_source(
      env, "{path: '" + dir.string() + "', camera: '" + (dir / "fixed.yaml").string() + "'}");
  CHECK(fixed->grab()->camera.T_robot_camera.translation().x() == 0.9);

  // A malformed camera.yaml beside the scene is reported with its file and line.
  std::ofstream(dir / "s1" / "camera.yaml") << "width: 8\nheight: six\n";
  auto broken = open_source(env, "{path: '" + (dir / "s1" / "scene.pcd").string() + "'}");
  auto bad = broken->grab();
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find((dir / "s1" / "camera.yaml").string() + ":") == 0);
}

TEST_CASE("pcd: a truncated frame fails with one error naming the file") {
  TestEnvironment env;
  const fs::path file = env.root() / "t.pcd";
  REQUIRE(sortcell::scene::save_cloud_binary(file, small_frame(1)).ok());
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 30);
  auto source = open_source(env, "{path: '" + file.string() + "'}");
  auto f = source->grab();
  REQUIRE_FALSE(f.ok());
  CHECK(f.message().rfind(file.string() + ": error: ", 0) == 0);
}

TEST_CASE("pcd: the real PCL milk scene and an OSD scene") {
  const fs::path data = SORTCELL_SHARED_DATA;
  const fs::path milk = data / "pcl" / "milk_cartoon_all_small_clorox.pcd";
  if (!fs::exists(milk)) {
    MESSAGE("shared data missing, skipped: " << milk);
    return;
  }
  TestEnvironment env;
  env.cell().camera = small_camera(0.0);
  auto source = open_source(env, "{path: '" + milk.string() + "'}");
  auto f = source->grab();
  REQUIRE_MESSAGE(f.ok(), f.message());
  CHECK(f->cloud->width == 640);
  CHECK(f->cloud->height == 480);
  CHECK(f->cloud->isOrganized());
  CHECK(sortcell::scene::count_finite(*f->cloud) == 241407);

  auto osd = open_source(env, "{path: '" + (data / "osd_mosd" / "test31.pcd").string() + "'}");
  auto o = osd->grab();
  REQUIRE_MESSAGE(o.ok(), o.message());
  CHECK(o->cloud->width == 640);
  CHECK(o->cloud->height == 480);
}

TEST_CASE("pcd: a scene written by another tool (raw binary PCD, nested camera, truth.xml)") {
  TestEnvironment env;
  const fs::path dir = env.root() / "other" / "scene_7";
  fs::create_directories(dir);
  // Written byte by byte, as an independent renderer would: float rgb, no VIEWPOINT line.
  const std::uint32_t w = 4, h = 2;
  {
    std::ofstream out(dir / "scene.pcd", std::ios::binary);
    out << "# .PCD v0.7 - written by hand\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
        << "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << w << "\nHEIGHT " << h << "\nPOINTS " << w * h
        << "\nDATA binary\n";
    for (std::uint32_t i = 0; i < w * h; ++i) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      float xyz[3] = {0.01f * static_cast<float>(i), 0.0f, 0.8f};
      if (i == 5) xyz[0] = xyz[1] = xyz[2] = nan;
      const std::uint32_t packed = (200u << 16) | (100u << 8) | 7u;  // r g b, alpha byte 0
      float rgb;
      std::memcpy(&rgb, &packed, 4);
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      out.write(reinterpret_cast<const char*>(&rgb), 4);
    }
  }
  std::ofstream(dir / "camera.yaml")
      << "width: 4\nheight: 2\nfx: 525\nfy: 525\ncx: 1.5\ncy: 0.5\nT_robot_camera:\n"
      << "  - [0, -0.5, 0.8660254037844387, 1.25]\n  - [-1, 0, 0, 0]\n"
      << "  - [0, -0.8660254037844387, -0.5, 0.75]\n  - [0, 0, 0, 1]\n";
  std::ofstream(dir / "truth.xml")
      << "<semantic_map frame=\"robot\"><object id=\"1\" category=\"fruit\" name=\"apple\" "
      << "colour=\"red\" x=\"0.5\" y=\"0\" z=\"0.04\" qx=\"0\" qy=\"0\" qz=\"0\" qw=\"1\" "
      << "length=\"0.08\" width=\"0.08\" height=\"0.07\"/></semantic_map>\n";

  auto source = open_source(env, "{path: '" + (env.root() / "other").string() + "'}");
  auto f = source->grab();
  REQUIRE_MESSAGE(f.ok(), f.message());
  CHECK(f->cloud->width == w);
  CHECK(f->cloud->height == h);
  CHECK(sortcell::scene::count_finite(*f->cloud) == w * h - 1);
  CHECK(f->cloud->at(2, 0).x == 0.02f);
  CHECK(f->cloud->at(2, 0).r == 200);
  CHECK(f->cloud->at(2, 0).g == 100);
  CHECK(f->cloud->at(2, 0).b == 7);
  CHECK(f->camera.intrinsics.cx == 1.5);
  CHECK(f->camera.T_robot_camera.translation().x() == 1.25);
  auto truth = sortcell::scene::read_semantic_map(dir / "truth.xml");
  REQUIRE_MESSAGE(truth.ok(), truth.message());
  CHECK(truth->objects.at(0).name == "apple");
}

// A whole scene from an independent renderer (raycast_scene.py: numpy ray casting of the
// bundled apple mesh on a table, files written without PCL): every hit pixel loads, and in
// the robot frame the points lie on the table or inside the apple's true box.
TEST_CASE("pcd: a scene rendered by an independent ray caster (Python and numpy)") {
  TestEnvironment env;
  const fs::path dir = env.root() / "raycast";
  fs::create_directories(dir);
  const std::string command = std::string(SORTCELL_PYTHON3) + " '" + SORTCELL_RAYCAST_SCRIPT +
                              "' '" + SORTCELL_RAYCAST_MESH + "' '" + dir.string() + "'";
  if (!run_helper_script(command, "python3 with numpy")) return;
  std::size_t hits = 0, apple_hits = 0;
  std::ifstream(dir / "hits.txt") >> hits >> apple_hits;
  REQUIRE(apple_hits > 500);

  auto source = open_source(env, "{path: '" + dir.string() + "'}");
  auto f = source->grab();
  REQUIRE_MESSAGE(f.ok(), f.message());
  CHECK(f->cloud->width == 640);
  CHECK(f->cloud->height == 480);
  CHECK(sortcell::scene::count_finite(*f->cloud) == hits);
  auto truth = sortcell::scene::read_semantic_map(dir / "truth.xml");
  REQUIRE_MESSAGE(truth.ok(), truth.message());
  const auto& apple = truth->objects.at(0);
  const Eigen::Vector3d half = apple.extents / 2 + Eigen::Vector3d::Constant(0.004);
  std::size_t on_table = 0, in_box = 0, red = 0;
  for (const auto& p : *f->cloud) {
    if (!std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = f->camera.T_robot_camera * p.getVector3fMap().cast<double>();
    if (std::abs(q.z()) < 0.004) {
      ++on_table;
    } else if (((q - apple.pose.translation()).cwiseAbs() - half).maxCoeff() < 0) {
      ++in_box;
      red += p.r > p.g + 30;
    }
  }
  MESSAGE(hits << " points: " << on_table << " on the table, " << in_box << " in the apple's box");
  CHECK(on_table + in_box > 0.995 * static_cast<double>(hits));
  CHECK(in_box > 0.9 * static_cast<double>(apple_hits));
  CHECK(red > 0.8 * static_cast<double>(in_box));  // colour survived the float rgb, alpha 0
}
