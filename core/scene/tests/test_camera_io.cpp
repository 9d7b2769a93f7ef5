#include <doctest/doctest.h>

#include "sortcell/scene/camera_io.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::TempDir;
using scene_test::write_text;

namespace {
const char* kCamera = R"(width: 640
height: 480
fx: 525
fy: 525.5
cx: 319.5
cy: 239.5
T_robot_camera: [0, 0, 1, 0.1,
                 -1, 0, 0, 0.2,
                 0, -1, 0, 0.75,
                 0, 0, 0, 1]
)";
}

TEST_CASE("camera.yaml: flat and nested transforms read the same") {
  TempDir dir;
  write_text(dir / "flat.yaml", kCamera);
  write_text(dir / "nested.yaml", R"(width: 640
height: 480
fx: 525
fy: 525.5
cx: 319.5
cy: 239.5
T_robot_camera:
  - [0, 0, 1, 0.1]
  - [-1, 0, 0, 0.2]
  - [0, -1, 0, 0.75]
  - [0, 0, 0, 1]
)");
  auto flat = scene::read_camera_yaml(dir / "flat.yaml");
  auto nested = scene::read_camera_yaml(dir / "nested.yaml");
  REQUIRE_MESSAGE(flat.ok(), flat.message());
  REQUIRE_MESSAGE(nested.ok(), nested.message());
  CHECK(flat->intrinsics.fy == 525.5);
  CHECK(flat->T_robot_camera.translation().z() == doctest::Approx(0.75));
  // The optical axis (camera z) points along robot x.
  CHECK((flat->T_robot_camera.linear() * Eigen::Vector3d::UnitZ()).x() == doctest::Approx(1));
  CHECK(flat->T_robot_camera.isApprox(nested->T_robot_camera));
}

TEST_CASE("camera.yaml: write and read back is equal") {
  TempDir dir;
  Camera c;
  c.intrinsics = {320, 240, 262.5, 263.25, 159.5, 119.5};
  c.T_robot_camera = Eigen::Translation3d(1.25, 0.01, 0.75) *
                     Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  REQUIRE(scene::write_camera_yaml(dir / "c.yaml", c).ok());
  auto back = scene::read_camera_yaml(dir / "c.yaml");
  REQUIRE_MESSAGE(back.ok(), back.message());
  CHECK(back->intrinsics.width == 320);
  CHECK(back->intrinsics.fy == 263.25);
  CHECK(back->T_robot_camera.matrix() == c.T_robot_camera.matrix());
}

TEST_CASE("camera.yaml: errors name file, line and what was expected") {
  TempDir dir;
  struct Case {
    std::string text, expect;
  } cases[] = {
      {"width: 640\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\nT_robot_camera: [1, 0, 0]\n",
       ":7:17: error: T_robot_camera: expected 16 numbers (row-major), found 3"},
      {"width: 640\nheight: 480\nfx: abc\nfy: 525\ncx: 319.5\ncy: 239.5\n"
       "T_robot_camera: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
       ":3:5: error: fx: expected a number, found 'abc'"},
      {"width: 640\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\n"
       "T_robot_camera: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
       ":1:1: error: camera: missing key 'cy'"},
      {"width: 640\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\nfz: 1\n"
       "T_robot_camera: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
       ":7:1: error: camera: unknown key 'fz'"},
      {"width: 640\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\n"
       "T_robot_camera: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
       "not a rotation"},
      {"width: 640\nheight: [480\n", "error:"},
      {"width: -3\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\n"
       "T_robot_camera: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
       ":1:8: error: width: expected a positive integer up to 100000"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const auto path = dir / ("bad" + std::to_string(n++) + ".yaml");
    write_text(path, c.text);
    auto r = scene::read_camera_yaml(path);
    REQUIRE_FALSE(r.ok());
    CAPTURE(r.message());
    CHECK(r.message().find(path.string()) == 0);
    CHECK(r.message().find(c.expect) != std::string::npos);
  }
  auto missing = scene::read_camera_yaml(dir / "nope.yaml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.message() == (dir / "nope.yaml").string() + ": error: cannot open file");
}
