// The project's own fruit library on scenes of its own renderer (core/render, the
// sensor model on).
//
// One pear of dataset A (seed 7030), lying on its side far from the camera with its
// axis along the view, so that its visible cap is round and spreads along no
// direction. The quarter-turn starts all leave a fit that contradicts free space, 55 deg
// off its yaw; the search from the finer yaws must place it.
//
// Seven fruit of dataset D (seed 7000) written through a linear tone curve, as a
// renderer or camera that does not encode sRGB would: the colour correction must name
// them all.
//
// A banana of the hard set H (seed 6012), 0.91 of the model's size, touching two fruit:
// its cluster measures 1.1 times the model, and the fit at that size overhangs the
// table at its tip. Shrunk until the camera no longer sees past it, it must be placed
// within 12 mm.
//
// A pear of the same scene, under a lemon: the fallback names it but turns it by 150
// deg, 21 mm off; fitted again from its pose turned about the vertical, it must be
// placed within 10 mm.
//
// A banana of the same scene, fully in view, that the fallback places 1 cm off: the points
// near its pose stop short of one end. Taken again from where the refit put it, and the
// banana sized and refitted on them, it must be placed within 6 mm.
//
// A banana of H seed 1017, fully in view: the fallback's fit of it stands 4 mm higher
// than the banana and 5.7 mm off. Its refit also started resting on the table, it must
// be placed within 3 mm.
//
// A banana of H seed 5008, a fifth of it hidden: sized about its centre it ends 12 %
// short and 15 mm off. Its size also grown with either end kept, it must be placed within
// 8 mm.
//
// A green apple of H seed 5006, two thirds hidden behind its neighbours: the fallback's
// pipeline, which sees only the cluster, finds 0.36 of the model's surface turned to the
// camera. Kept down to 0.3 when round and hidden where unseen, it must be placed within
// 1 cm.
//
// A banana of H seed 6014 leaning on an apple, fully in view: the camera sees part of
// its underside, which the model built from views above a table lacks, so the fit of
// the model as built slides off it. With the underside filled, the axis fit must place it
// within 15 mm.
//
// A pear on a pile of H seed 6019, 12 cm up: the fallback names it 1.04 times the model's
// size, which contradicts free space; sized again and refitted it passes, and must be
// placed within 6 mm.
//
// A flat red disc of H seed 6018 among fruit: the fallback fits a strawberry to its rim,
// sunk half into the table, and that object must be refused.
//
// A red disc of H seed 9117 leaning on a mug, its face turned to the camera: its points
// (flatness 0.16) are flatter than any view of the apple seen from about the camera's
// elevation (0.24 or more), but not than the apple's cap seen from straight above
// (0.16). Compared with the views from about the camera's elevation, it must be refused.
//
// A lemon of H seed 5010, fully in view, touching a box of nearly its colour: the
// fallback names nothing in their cluster. Fitted from the seeds spread over it, the
// lemon must be placed within 5 mm.
//
// Two bananas of H seed 2005 touching end to side, fully in view: one cluster, too
// little of it elongated for the axis fit and too smooth for the fallback. Started from
// the seeds at eight yaws, one banana is fitted and the other named in what it leaves;
// both must be placed within 1 cm. Their outline meets the other banana over much of
// what the sensor returns beside it, so the elongated models' outline test is looser.
//
// The distractors of H seed 6012: fitted from seeds, a fruit model takes a patch of a
// can, whose surface goes on past the model's outline and whose points lie flat; refused
// for either, no fruit may be named on any distractor.
//
// The same from a camera 1.54 m from the table (H seed 8000), where the sensor's depth
// steps (7.5 mm) exceed the 6 mm within which a surface goes on: that step grows with
// the squared range as the clustering gap does, and no fruit may be named on a red box.
//
// Big and small red and green apples and carambolas (the renderer's 1.2 and 0.8 times the
// model) beside an apple of the model's size, apart on the table (examples/sizes_world.yaml):
// each must be named with its colour and size class.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/perception/colour.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/world.hpp"

namespace fs = std::filesystem;
using namespace sortcell;
using namespace sortcell::conformance;

namespace {
// Scene `seed` of dataset `set`, as `sortcell synth --dataset SET --seed SEED` renders it.
render::SyntheticScene rendered(const std::string& set, std::uint64_t seed,
                                const CellGeometry& cell = render::default_cell()) {
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE_MESSAGE(catalogue.ok(), (catalogue.ok() ? "" : catalogue.message()));
  auto spec = render::dataset_spec(set, seed, **catalogue);
  REQUIRE(spec.ok());
  auto scene =
      render::synthesise(*spec, cell, seed, **catalogue, render::dataset_placement(set), {});
  REQUIRE(scene.ok());
  return std::move(*scene);
}

// The frame the camera of `scene` gives as `cloud` (the scene's own by default).
Frame frame_of(const render::SyntheticScene& scene, const std::string& origin,
               Cloud::Ptr cloud = nullptr) {
  Frame frame;
  frame.cloud = cloud ? std::move(cloud) : scene.cloud;
  frame.camera = scene.camera;
  frame.origin = origin;
  return frame;
}

// The named objects of the recogniser on the project's fruit library, with `extra`
// parameters (", name: value ...") added.
std::vector<SceneObject> recognised(const Frame& frame, const std::string& extra) {
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  const std::string params = "{models: '" + (fs::path(SORTCELL_CONFIGS) / "models/fruit").string() +
                             "', descriptor: none, icp: all" + extra + "}";
  auto recogniser = configured<Recogniser>(*lib, env, params);
  auto result = recogniser->recognise(frame);
  REQUIRE(result.ok());
  return named(*result);
}

// How many of the recognised objects (with `extra` parameters) `counted` holds for.
template <typename Counted>
int count_named(const Frame& frame, const std::string& extra, Counted counted) {
  const auto objects = recognised(frame, extra);
  return static_cast<int>(std::count_if(objects.begin(), objects.end(), counted));
}

// How many objects of the recogniser (with `extra` parameters) are named within 5 cm of
// a distractor of `scene` and nearer it than any fruit.
int named_on_distractors(const render::SyntheticScene& scene, const Frame& frame,
                         const std::string& extra) {
  return count_named(frame, extra, [&](const SceneObject& o) {
    const SceneObject* nearest = nullptr;
    double best = 1.0;
    for (const SceneObject& t : scene.truth.objects)
      if (const double d = (t.pose.translation() - o.pose.translation()).norm(); d < best)
        best = d, nearest = &t;
    return nearest && nearest->category == "distractor" && best < 0.05;
  });
}

// Dataset H, seed 6012, rendered once for the cases that read it.
const render::SyntheticScene& h_6012() {
  static const render::SyntheticScene scene = rendered("H", 6012);
  return scene;
}

// The truth object called `name` within 2 cm of `near`.
const SceneObject& truth_near(const render::SyntheticScene& scene, const std::string& name,
                              const Eigen::Vector3d& near) {
  const SceneObject* found = nullptr;
  for (const SceneObject& t : scene.truth.objects)
    if (t.name == name && (t.pose.translation() - near).norm() < 0.02) found = &t;
  REQUIRE(found != nullptr);
  return *found;
}

// The distance (m) from `truth` to the object of its name among `objects` nearest it (1 m
// when there is none).
double error_in(const std::vector<SceneObject>& objects, const SceneObject& truth) {
  double best = 1.0;
  for (const SceneObject& o : objects)
    if (o.name == truth.name)
      best = std::min(best, (o.pose.translation() - truth.pose.translation()).norm());
  return best;
}

// error_in the objects recognised in `frame` with `extra` parameters.
double error_of(const Frame& frame, const SceneObject& truth, const std::string& extra) {
  return error_in(recognised(frame, extra), truth);
}

// error_of for the truth object `name` near `near` in the frame of `scene` (called
// `origin`): as configured, and with the parameters `without` that turn a mechanism off.
struct Errors {
  double with, without;
};
Errors errors_of(const render::SyntheticScene& scene, const std::string& origin,
                 const std::string& name, const Eigen::Vector3d& near, const std::string& without) {
  const SceneObject& truth = truth_near(scene, name, near);
  const Frame frame = frame_of(scene, origin);
  return {error_of(frame, truth, ""), error_of(frame, truth, without)};
}
}  // namespace

TEST_CASE("a pear seen end-on is placed by the search from finer yaws") {
  const render::SyntheticScene scene = rendered("A", 7030);
  REQUIRE(scene.truth.objects.size() >= 1);
  const SceneObject& pear = scene.truth.objects.front();
  REQUIRE(pear.name == "pear");
  const Frame frame = frame_of(scene, "dataset A, seed 7030");

  auto error = [&](const std::string& extra) {
    const auto objects = recognised(frame, extra);
    REQUIRE(objects.size() == 1);
    CHECK(objects[0].name == "pear");
    return (objects[0].pose.translation() - pear.pose.translation()).norm();
  };
  const double finer = error("");
  const double quarter_turns = error(", fine_yaws: 0, clean_violation: 1");
  CHECK(finer < 0.005);
  CHECK(quarter_turns > 0.01);  // the test has teeth: without the search the pear is off
}

TEST_CASE("fruit seen through another tone curve are named after the colour correction") {
  const render::SyntheticScene scene = rendered("D", 7000);
  std::vector<SceneObject> fruit;
  for (const SceneObject& t : scene.truth.objects)
    if (t.category == "fruit") fruit.push_back(t);
  REQUIRE(fruit.size() == 7);
  auto linear = std::make_shared<Cloud>(*scene.cloud);
  perception::Indices all(linear->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  perception::correct_colours(perception::colour_table({2.2, 1.0, 1.0}), all, *linear);
  const Frame frame = frame_of(scene, "dataset D, seed 7000, tone curve 2.2", linear);

  // Truth fruit with an object of their name within 2 cm.
  auto named_right = [&](const std::string& extra) {
    const auto objects = recognised(frame, extra);
    int right = 0;
    for (const SceneObject& t : fruit)
      for (const SceneObject& o : objects)
        if (o.name == t.name && (o.pose.translation() - t.pose.translation()).norm() < 0.02) {
          ++right;
          break;
        }
    return right;
  };
  const int corrected = named_right("");
  const int as_seen = named_right(", colour_correction: false");
  CHECK(corrected == 7);
  CHECK(as_seen < corrected);  // the test has teeth: uncorrected, fruit are lost
}

TEST_CASE("a fit the camera sees past is shrunk: a banana touching its neighbours") {
  const auto [shrunk, kept] = errors_of(h_6012(), "dataset H, seed 6012", "banana",
                                        {0.74, -0.18, 0.02}, ", max_overhang: 0");
  CHECK(shrunk < 0.012);
  CHECK(kept > 0.015);  // the test has teeth: at the cluster's size it is 18 mm off
}

TEST_CASE("the fallback's objects are fitted again: a pear it turned half round") {
  const auto [refitted, as_found] = errors_of(h_6012(), "dataset H, seed 6012", "pear",
                                              {0.66, -0.13, 0.05}, ", fallback_refit: false");
  CHECK(refitted < 0.01);
  CHECK(as_found > 0.015);  // the test has teeth: as the fallback placed it, 21 mm off
}

TEST_CASE("a fallback object is sized again on the points near its refit: a banana") {
  const auto [again, once] = errors_of(h_6012(), "dataset H, seed 6012", "banana",
                                       {0.615, 0.127, 0.038}, ", fallback_second_rescale: 0");
  CHECK(again < 0.006);
  CHECK(once > 0.008);  // the test has teeth: sized once, on the points near the fallback's pose
}

TEST_CASE("a fallback object placed above the table is also refitted resting on it: a banana") {
  const auto [dropped, floating] = errors_of(rendered("H", 1017), "dataset H, seed 1017", "banana",
                                             {0.383, 0.258, 0.033}, ", fallback_drop: 0");
  CHECK(dropped < 0.003);
  CHECK(floating > 0.0045);  // the test has teeth: refitted only where the fallback put it
}

TEST_CASE("an elongated fit is also grown from either end: a banana with a hidden end") {
  const auto [grown, centred] = errors_of(rendered("H", 5008), "dataset H, seed 5008", "banana",
                                          {0.719, 0.352, 0.055}, ", grow_from_ends: false");
  CHECK(grown < 0.008);
  CHECK(centred > 0.012);  // the test has teeth: grown about its centre it stays short
}

TEST_CASE("a fruit mostly hidden behind others is named by the fallback: a green apple") {
  const auto [named, refused] = errors_of(rendered("H", 5006), "dataset H, seed 5006", "apple",
                                          {0.299, 0.394, 0.052}, ", fallback_min_visible: 0.4");
  CHECK(named < 0.01);
  CHECK(refused > 0.02);  // the test has teeth: at the pipeline's own bound it is unknown
}

TEST_CASE("a leaning banana is fitted by the model with its underside filled") {
  const auto [filled, as_built] = errors_of(rendered("H", 6014), "dataset H, seed 6014", "banana",
                                            {0.38, -0.21, 0.03}, ", fill_underside: false");
  CHECK(filled < 0.015);
  CHECK(as_built > 0.02);  // the test has teeth: the model as built names no banana there
}

TEST_CASE("a fallback object free space refuses is kept when its refit passes: a pear") {
  const auto [refitted, as_found] = errors_of(rendered("H", 6019), "dataset H, seed 6019", "pear",
                                              {0.54, -0.16, 0.12}, ", fallback_refit: false");
  CHECK(refitted < 0.006);
  CHECK(as_found > 0.02);  // the test has teeth: as the fallback placed it, it is refused
}

TEST_CASE("a fallback object sunk into the table is refused: a strawberry on a red disc") {
  const render::SyntheticScene scene = rendered("H", 6018);
  const SceneObject* disc = nullptr;
  for (const SceneObject& t : scene.truth.objects)
    if (t.model == "distractor_disc" && t.colour == "red") disc = &t;
  REQUIRE(disc != nullptr);
  const Frame frame = frame_of(scene, "dataset H, seed 6018");
  // Named objects within 4 cm of the disc's centre (the strawberry lay 3 cm from it).
  auto named_on_disc = [&](const std::string& extra) {
    return count_named(frame, extra, [&](const SceneObject& o) {
      return (o.pose.translation() - disc->pose.translation()).norm() < 0.04;
    });
  };
  CHECK(named_on_disc("") == 0);
  CHECK(named_on_disc(", fallback_min_centre_height: 0") == 1);  // the test has teeth
}

TEST_CASE(
    "a red disc leaning on a mug is refused: flatness against views from the camera's elevation") {
  const render::SyntheticScene scene = rendered("H", 9117);
  const Frame frame = frame_of(scene, "dataset H, seed 9117");
  CHECK(named_on_distractors(scene, frame, "") == 0);
  // The test has teeth: against the apple's flattest view from any elevation (its cap
  // seen from straight above), the disc is an apple.
  CHECK(named_on_distractors(scene, frame, ", flatness_elevation_window_deg: 0") == 1);
}

TEST_CASE("a cluster the fallback names nothing in is fitted from seeds: a lemon by a box") {
  const auto [seeded, unseeded] = errors_of(rendered("H", 5010), "dataset H, seed 5010", "lemon",
                                            {0.435, -0.048, 0.025}, ", seed_spacing: 0");
  CHECK(seeded < 0.005);
  CHECK(unseeded > 0.02);  // the test has teeth: without the seeds no lemon is named there
}

TEST_CASE("a cluster of two touching bananas is fitted from seeds") {
  const render::SyntheticScene scene = rendered("H", 2005);
  const Frame frame = frame_of(scene, "dataset H, seed 2005");
  const auto seeded = recognised(frame, "");
  // Teeth: held to the round fruit's outline test, neither banana is named.
  const auto held_as_round = recognised(frame, ", seed_max_continued_elongated: 0.05");
  for (const Eigen::Vector3d& near :
       {Eigen::Vector3d(0.571, -0.206, 0.018), Eigen::Vector3d(0.455, -0.175, 0.047)}) {
    const SceneObject& banana = truth_near(scene, "banana", near);
    CHECK(error_in(seeded, banana) < 0.01);
    CHECK(error_in(held_as_round, banana) > 0.02);
  }
}

TEST_CASE("a seeded fit whose outline the surface goes on past is refused: fruit on a can") {
  const Frame frame = frame_of(h_6012(), "dataset H, seed 6012");
  CHECK(named_on_distractors(h_6012(), frame, "") == 0);
  // Teeth: the can's patches are flat too, so the seeds' flat test refuses them as well.
  CHECK(named_on_distractors(h_6012(), frame, ", seed_max_continued: 1, seed_max_flat_excess: 0") >
        0);
}

TEST_CASE("a seeded fit on a box's face is refused from a camera 1.54 m away too") {
  // The default camera moved back along its viewing direction, to (1.60, 0, 1.125).
  CellGeometry far = render::default_cell();
  far.camera.T_robot_camera.translation() = Eigen::Vector3d(1.60, 0.0, 1.125);
  const render::SyntheticScene scene = rendered("H", 8000, far);
  const Frame frame = frame_of(scene, "dataset H, seed 8000, camera at 1.54 m");
  CHECK(named_on_distractors(scene, frame, "") == 0);
  CHECK(named_on_distractors(scene, frame, ", seed_max_continued: 1") > 0);  // teeth
}

TEST_CASE("big and small apples, red and green apples and carambolas are told apart") {
  auto spec = scene::read_world_spec(fs::path(SORTCELL_EXAMPLES) / "sizes_world.yaml");
  REQUIRE_MESSAGE(spec.ok(), (spec.ok() ? "" : spec.message()));
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE(catalogue.ok());
  for (const std::uint64_t seed : {1, 2, 3}) {
    auto scene = render::synthesise(*spec, render::default_cell(), seed, **catalogue, {}, {});
    REQUIRE(scene.ok());
    const auto found = recognised(frame_of(*scene, "sizes"), "");
    int sized = 0;
    for (const SceneObject& t : scene->truth.objects) {
      if (t.category != "fruit") continue;
      sized += !t.size_class.empty();
      const bool named = std::any_of(found.begin(), found.end(), [&](const SceneObject& o) {
        return o.name == t.name && o.colour == t.colour && o.size_class == t.size_class &&
               (o.pose.translation() - t.pose.translation()).norm() < 0.02;
      });
      CHECK_MESSAGE(named, "seed " << seed << ": " << t.size_class << " " << t.colour << " "
                                   << t.name << " not named so");
    }
    CHECK(sized == 6);
  }
}
