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
// Its camera's depth bleeds a pixel or two over each outline, so every cluster holds a
// rim of pixels at the fruit's depth in the table's colour: 4-7 mm wider, with the
// table's colour in the histogram, several clusters of its "apart" scene of seed 5 match
// no view. With those pixels peeled (`mixed_outline_rings`) each fruit must be named by
// its views; without, the fallback has to name one.
//
// In its "touching" scene of seed 14 a red can of an apple's size (7 x 7 x 6 cm) stands
// among the fruit. Fitted from seeds, an apple model explains its points as closely as a
// fruit's, but a third more of them lie on one plane (the lid) than of the apple's own
// surface: it must not be named. Its points also lie flatter than any apple view seen from
// about the camera's elevation, so that test alone refuses it too; with both off it is
// named.
//
// Needs /usr/bin/python3 with numpy, PIL and scipy (python3-numpy, python3-pil,
// python3-scipy); skipped without.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/helper_script.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/perception/evaluation.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace fs = std::filesystem;
using namespace sortcell;
using namespace sortcell::conformance;

namespace {
struct Rendered {
  Frame frame;
  SemanticMap truth;
};

// Scene `seed` of the other renderer's set `set` (written under `env`); nullopt when the
// renderer cannot run here.
std::optional<Rendered> rendered(const TestEnvironment& env, const std::string& set, int seed) {
  const fs::path out = env.root() / "other";
  const std::string command = std::string(SORTCELL_PYTHON3) + " '" + SORTCELL_OTHER_RENDERER +
                              "' --set " + set + " --seed " + std::to_string(seed) + " --out '" +
                              out.string() + "'";
  if (!run_helper_script(command, "python3 with numpy, PIL and scipy")) return std::nullopt;
  const fs::path scene = out / ("scene_" + std::to_string(seed));
  auto cloud = scene::load_cloud(scene / "scene.pcd");
  REQUIRE_MESSAGE(cloud.ok(), cloud.message());
  auto camera = scene::read_camera_yaml(scene / "camera.yaml");
  REQUIRE_MESSAGE(camera.ok(), camera.message());
  auto truth = scene::read_semantic_map(scene / "truth.xml");
  REQUIRE_MESSAGE(truth.ok(), truth.message());
  Rendered r;
  r.frame.cloud = *cloud;
  r.frame.camera = *camera;
  r.frame.origin = scene.string();
  r.truth = std::move(*truth);
  return r;
}

// The objects the recogniser names in the scene, with `extra` parameters (", name: value").
std::vector<SceneObject> recognised(TestEnvironment& env, const Rendered& scene,
                                    const std::string& extra = "") {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  auto recogniser =
      configured<Recogniser>(*lib, env,
                             "{models: '" + (fs::path(SORTCELL_CONFIGS) / "models/fruit").string() +
                                 "', descriptor: none, icp: all" + extra + "}");
  auto result = recogniser->recognise(scene.frame);
  REQUIRE(result.ok());
  return result->objects;
}

// Objects recognised in the scene, scored as `sortcell eval` scores: name (apples: and
// colour), centre within 2 cm.
perception::SceneScore score_of(const Rendered& scene, std::vector<SceneObject> objects) {
  SemanticMap map;
  map.objects = std::move(objects);
  perception::SceneScore score = perception::score_scene(map, scene.truth);
  for (const auto& note : score.notes) MESSAGE(note);
  return score;
}

perception::SceneScore scored(TestEnvironment& env, const Rendered& scene,
                              const std::string& extra = "") {
  return score_of(scene, recognised(env, scene, extra));
}

int named_by_fallback(const std::vector<SceneObject>& objects) {
  return static_cast<int>(std::count_if(objects.begin(), objects.end(), [](const SceneObject& o) {
    const auto by = o.extra.find("recognised_by");
    return by != o.extra.end() && by->second == "fallback";
  }));
}
}  // namespace

TEST_CASE("fruit apart in a scene of another renderer and depth camera are all named") {
  TestEnvironment env;
  const auto scene = rendered(env, "apart", 1);
  if (!scene) return;
  const auto score = scored(env, *scene);
  CHECK(score.truth == 7);
  CHECK(score.accurate == 7);
  CHECK(score.false_positives == 0);
  CHECK(score.unknown == 0);
}

TEST_CASE("fruit whose depth bled over their outlines are named by their views") {
  TestEnvironment env;
  const auto scene = rendered(env, "apart", 5);
  if (!scene) return;
  const auto objects = recognised(env, *scene);
  CHECK(named_by_fallback(objects) == 0);
  CHECK(score_of(*scene, objects).accurate == 7);
  CHECK(named_by_fallback(recognised(env, *scene, ", mixed_outline_rings: 0")) > 0);
}

TEST_CASE("a can of an apple's size and colour is not named apple: its lid is flat") {
  TestEnvironment env;
  const auto scene = rendered(env, "touching", 14);
  if (!scene) return;
  CHECK(scored(env, *scene).distractors_named == 0);
  CHECK(scored(env, *scene, ", seed_max_flat_excess: 0").distractors_named == 0);
  CHECK(scored(env, *scene, ", flatness_elevation_window_deg: 0").distractors_named == 0);
  CHECK(scored(env, *scene, ", seed_max_flat_excess: 0, flatness_elevation_window_deg: 0")
            .distractors_named == 1);
}
