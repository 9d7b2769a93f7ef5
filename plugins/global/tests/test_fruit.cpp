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
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <filesystem>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/perception/colour.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/render/scene.hpp"

namespace fs = std::filesystem;

TEST_CASE("a pear seen end-on is placed by the search from finer yaws") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE_MESSAGE(catalogue.ok(), (catalogue.ok() ? "" : catalogue.message()));
  constexpr std::uint64_t kSeed = 7030;
  auto spec = render::dataset_spec("A", kSeed, **catalogue);
  REQUIRE(spec.ok());
  auto scene = render::synthesise(*spec, render::default_cell(), kSeed, **catalogue,
                                  render::dataset_placement("A"), {});
  REQUIRE(scene.ok());
  REQUIRE(scene->truth.objects.size() >= 1);
  const SceneObject& pear = scene->truth.objects.front();
  REQUIRE(pear.name == "pear");
  Frame frame;
  frame.cloud = scene->cloud;
  frame.camera = scene->camera;
  frame.origin = "dataset A, seed 7030";

  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  const std::string params = "{models: '" + (fs::path(SORTCELL_CONFIGS) / "models/fruit").string() +
                             "', descriptor: none, icp: all";
  auto error = [&](const std::string& extra) {
    auto recogniser = configured<Recogniser>(*lib, env, params + extra + "}");
    auto result = recogniser->recognise(frame);
    REQUIRE(result.ok());
    const auto objects = named(*result);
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
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE_MESSAGE(catalogue.ok(), (catalogue.ok() ? "" : catalogue.message()));
  constexpr std::uint64_t kSeed = 7000;
  auto spec = render::dataset_spec("D", kSeed, **catalogue);
  REQUIRE(spec.ok());
  auto scene = render::synthesise(*spec, render::default_cell(), kSeed, **catalogue,
                                  render::dataset_placement("D"), {});
  REQUIRE(scene.ok());
  std::vector<SceneObject> fruit;
  for (const SceneObject& t : scene->truth.objects)
    if (t.category == "fruit") fruit.push_back(t);
  REQUIRE(fruit.size() == 7);
  auto linear = std::make_shared<Cloud>(*scene->cloud);
  perception::Indices all(linear->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  perception::correct_colours(perception::colour_table({2.2, 1.0, 1.0}), all, *linear);
  Frame frame;
  frame.cloud = linear;
  frame.camera = scene->camera;
  frame.origin = "dataset D, seed 7000, tone curve 2.2";

  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  const std::string params = "{models: '" + (fs::path(SORTCELL_CONFIGS) / "models/fruit").string() +
                             "', descriptor: none, icp: all";
  // Truth fruit with an object of their name within 2 cm.
  auto named_right = [&](const std::string& extra) {
    auto recogniser = configured<Recogniser>(*lib, env, params + extra + "}");
    auto result = recogniser->recognise(frame);
    REQUIRE(result.ok());
    int right = 0;
    for (const SceneObject& t : fruit)
      for (const SceneObject& o : named(*result))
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
