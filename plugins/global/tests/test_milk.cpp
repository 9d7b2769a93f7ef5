// The real PCL milk scene (shared data): configs/milk_scene.yaml's recogniser must
// find the carton within 5 mm (and 2 degrees) of its true pose.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <filesystem>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_library.hpp"

namespace fs = std::filesystem;

TEST_CASE("the milk carton of PCL's real scene is found at its pose") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  const fs::path scene_file =
      fs::path(SORTCELL_SHARED_DATA) / "pcl/milk_cartoon_all_small_clorox.pcd";
  if (!fs::exists(scene_file)) {
    MESSAGE("shared data missing (" << scene_file.string() << "): skipped");
    return;
  }
  const fs::path config = fs::path(SORTCELL_CONFIGS) / "milk_scene.yaml";
  const YAML::Node root = YAML::LoadFile(config.string());
  const YAML::Node params = root["plugins"]["recogniser"]["params"];
  REQUIRE(params);
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto checked = validate_params(params, lib->info().parameters, config.string(), "global",
                                 config.parent_path());
  REQUIRE_MESSAGE(checked.ok(), (checked.ok() ? "" : to_error(checked.problems).message));
  auto created = lib->create<Recogniser>();
  REQUIRE(created.ok());
  auto recogniser = *created;
  auto status = recogniser->configure(env.context(), checked.params);
  REQUIRE_MESSAGE(status.ok(), (status.ok() ? "" : status.message()));

  auto cloud = scene::load_cloud(scene_file);
  REQUIRE(cloud.ok());
  Frame frame;
  frame.cloud = *cloud;
  frame.origin = scene_file.string();  // camera: identity extrinsic, Kinect intrinsics
  auto result = recogniser->recognise(frame);
  REQUIRE_MESSAGE(result.ok(), (result.ok() ? "" : result.message()));
  std::string stages;
  for (const auto& [stage, ms] : result->stage_ms) stages += " " + stage + " " + std::to_string(ms);
  MESSAGE("stage ms:" << stages);
  auto library = scene::load_model_library(checked.params.get_path("models"));
  REQUIRE(library.ok());

  int cartons = 0;
  for (const auto& o : result->objects) {
    if (o.name != "milk") continue;
    ++cartons;
    const auto* model = library->find(o.model);
    REQUIRE(model);
    const auto pose = model->extra["scene_pose"].as<std::vector<double>>();
    REQUIRE(pose.size() == 16);
    Eigen::Isometry3d truth;
    for (int i = 0; i < 16; ++i) truth.matrix()(i / 4, i % 4) = pose[i];
    const Eigen::Vector3d centre = truth * model->box_centre;
    const double error = (o.pose.translation() - centre).norm();
    const double angle =
        Eigen::AngleAxisd(o.pose.linear().transpose() * truth.linear()).angle() * 180.0 / M_PI;
    MESSAGE("milk (" << o.model << "): translation error " << 1000 * error << " mm, rotation error "
                     << angle << " deg");
    CHECK(error < 0.005);
    CHECK(angle < 2.0);
  }
  CHECK(cartons == 1);
}
