// The project's fruit library on a scene it was not built beside: bench/other_renderer.py,
// a renderer written apart from sortcell's (its own z-buffer in numpy over the shared YCB
// meshes and full-size textures, light in linear space with a specular lobe and cast
// shadows, an active-stereo depth camera at another pose: disparity noise correlated over
// neighbouring pixels, no depth where the second imager cannot see, foreground depth
// bleeding over edges; a green apple of a Granny Smith's green, not the library's).
//
// Its "apart" scene of seed 1 holds seven fruit, a green apple among them. Each must be
// named, with its colour, within 2 cm. Its table is noisier than the default camera's
// (3 mm about the plane, 1.7 mm): with the table height fixed at `min_height` ten patches
// of it were reported as unknown objects; grown with the noise, none may be.
//
// Needs /usr/bin/python3 with numpy and PIL (python3-numpy, python3-pil); skipped without.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/perception/evaluation.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace fs = std::filesystem;
using namespace sortcell;
using namespace sortcell::conformance;

TEST_CASE("fruit apart in a scene of another renderer and depth camera are all named") {
  TestEnvironment env;
  const fs::path out = env.root() / "other";
  const std::string command = std::string(SORTCELL_PYTHON3) + " '" + SORTCELL_OTHER_RENDERER +
                              "' --set apart --seed 1 --out '" + out.string() + "'";
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) == 77 ||
      WEXITSTATUS(status) == 127) {
    MESSAGE("python3 with numpy and PIL missing, skipped: " << command);
    return;
  }
  REQUIRE_MESSAGE(WEXITSTATUS(status) == 0, command);
  const fs::path scene = out / "scene_1";
  auto cloud = scene::load_cloud(scene / "scene.pcd");
  REQUIRE_MESSAGE(cloud.ok(), cloud.message());
  auto camera = scene::read_camera_yaml(scene / "camera.yaml");
  REQUIRE_MESSAGE(camera.ok(), camera.message());
  auto truth = scene::read_semantic_map(scene / "truth.xml");
  REQUIRE_MESSAGE(truth.ok(), truth.message());
  REQUIRE(truth->objects.size() == 7);

  Frame frame;
  frame.cloud = *cloud;
  frame.camera = *camera;
  frame.origin = scene.string();
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  auto recogniser =
      configured<Recogniser>(*lib, env,
                             "{models: '" + (fs::path(SORTCELL_CONFIGS) / "models/fruit").string() +
                                 "', descriptor: none, icp: all}");
  auto result = recogniser->recognise(frame);
  REQUIRE(result.ok());

  // Scored as `sortcell eval` scores: name (apples: and colour), centre within 2 cm.
  SemanticMap recognised;
  recognised.objects = result->objects;
  const perception::SceneScore score = perception::score_scene(recognised, *truth);
  for (const auto& note : score.notes) MESSAGE(note);
  CHECK(score.accurate == 7);
  CHECK(score.false_positives == 0);
  CHECK(score.unknown == 0);
}
