// `sortcell recognise --image`: the drawing of boxes, axes and labels.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "recognition_image.hpp"

namespace {

using sortcell::Camera;
using sortcell::SceneObject;
using sortcell::SemanticMap;

sortcell::render::Image black(int w, int h) {
  sortcell::render::Image image;
  image.width = w, image.height = h;
  image.rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  return image;
}

std::array<int, 3> at(const sortcell::render::Image& image, int x, int y) {
  const auto* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
  return {p[0], p[1], p[2]};
}

SceneObject object(const std::string& name, const std::string& category) {
  SceneObject o;
  o.name = name, o.category = category, o.colour = "red";
  o.pose.translation() = Eigen::Vector3d(0, 0, 1);  // 1 m in front of the camera
  o.extents = Eigen::Vector3d(0.1, 0.1, 0.1);
  return o;
}

}  // namespace

TEST_CASE("a named object is drawn as a green box with axes and a label above it") {
  auto image = black(640, 480);
  Camera camera;  // identity extrinsic: the robot frame is the camera frame
  SemanticMap map;
  map.objects.push_back(object("apple", "fruit"));
  sortcell::cli::draw_recognition(image, camera, map);
  // The near face (z = 0.95) reaches 525 * 0.05 / 0.95 = 27.6 px right of the centre.
  const auto edge = at(image, 347, 250);  // the near face's right edge
  CHECK(edge[1] > 200);
  CHECK(edge[0] < 100);
  // The x axis (red) starts at the centre pixel and runs to the right.
  CHECK(at(image, 325, 240)[0] == 255);
  // The label plate sits above the box.
  int lit = 0;
  for (int y = 180; y < 212; ++y)
    for (int x = 250; x < 390; ++x) lit += at(image, x, y)[1] > 200;
  CHECK(lit > 20);
}

TEST_CASE("unknown objects are red; containers and objects behind the camera are not drawn") {
  auto image = black(640, 480);
  Camera camera;
  SemanticMap map;
  map.objects.push_back(object("unknown", "unknown"));
  sortcell::cli::draw_recognition(image, camera, map);
  CHECK(at(image, 347, 250)[0] > 200);
  CHECK(at(image, 347, 250)[1] < 100);

  auto untouched = black(640, 480);
  SemanticMap others;
  others.objects.push_back(object("basket", "container"));
  auto behind = object("apple", "fruit");
  behind.pose.translation() = Eigen::Vector3d(0, 0, -1);
  others.objects.push_back(behind);
  sortcell::cli::draw_recognition(untouched, camera, others);
  CHECK(untouched.rgb == black(640, 480).rgb);
}
