// The project's own fruit library on a scene of its own renderer (core/render, the
// sensor model on): one pear of dataset A (seed 7030), lying on its side far from the
// camera with its axis along the view, so that its visible cap is round and spreads
// along no direction. The quarter-turn starts all leave a fit that contradicts free
// space, 55 deg off its yaw; the search from the finer yaws must place it.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <filesystem>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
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
