// The paper's offline modelling end to end: views of a mesh rendered with the Kinect noise
// model beside a checkerboard, each view's pose found from the board, the model built.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "sortcell/calibration/checkerboard.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/model_builder.hpp"

using namespace sortcell;

namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           fmt::format("sortcell-calibration-{}-{}", ::getpid(), counter++);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

// The size within 2 mm, with and without the Kinect noise model: the MLS smoothing of the
// merged views takes out the 1 to 5 mm the noise's spread adds to a box of raw points.
TEST_CASE("model from views: a mesh's size from board-posed rendered views") {
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE_MESSAGE(catalogue.ok(), catalogue.message());
  const calibration::BoardSpec board{7, 10, 0.025};
  const scene::WorldBoardSpec spec{7, 10, 0.025,
                                   scene::pose_from_xyz_rpy(0.0, -0.27, 0.0005, 0, 0, 0)};
  struct Case {
    const char* model;
    bool noise;
  };
  for (const Case c : {Case{"013_apple", false}, Case{"013_apple", true}, Case{"016_pear", true}}) {
    const char* model = c.model;
    CAPTURE(model);
    CAPTURE(c.noise);
    render::RenderOptions options;
    options.noise.enabled = c.noise;
    auto views = render::render_board_views(**catalogue, model, "", 1.0, spec, {0, 0}, 8, 0.7, 40.0,
                                            options);
    REQUIRE_MESSAGE(views.ok(), views.message());
    TempDir dir;
    std::string listed;
    for (std::size_t k = 0; k < views->size(); ++k) {
      const auto& v = (*views)[k];
      auto found = calibration::find_board(*v.cloud, v.camera.intrinsics, board);
      REQUIRE_MESSAGE(found.ok(), found.message());
      const Eigen::Isometry3d pose = found->T_camera_board.inverse();
      const Eigen::Isometry3d truth = spec.pose.inverse() * v.camera.T_robot_camera;
      CHECK(calibration::translation_error(pose, truth) < 0.002);
      CHECK(calibration::rotation_error_deg(pose, truth) < 0.3);
      const auto file = fmt::format("view_{}.pcd", k);
      REQUIRE(scene::save_cloud_binary(dir.path / file, *v.cloud).ok());
      std::string numbers;
      for (int i = 0; i < 16; ++i) {
        numbers += fmt::format("{}{:.9g}", i ? ", " : "", pose.matrix()(i / 4, i % 4));
      }
      listed += fmt::format("  - {{cloud: {}, pose: [{}]}}\n", file, numbers);
    }
    std::ofstream(dir.path / "build.yaml")
        << "id: test\nname: thing\nobject_hint: [0, 0.27, 0.04]\nviews:\n"
        << listed;
    auto config = scene::read_model_build_config(dir.path / "build.yaml");
    REQUIRE_MESSAGE(config.ok(), config.message());
    auto built = scene::build_model(*config);
    REQUIRE_MESSAGE(built.ok(), built.message());
    auto box = (*catalogue)->box(model);
    REQUIRE(box.ok());
    const Eigen::Vector3d truth = box->sizes().cast<double>();
    MESSAGE((std::string(model) + (c.noise ? " (Kinect noise)" : " (no noise)"))
            << ": built " << 1000 * built->extents.transpose() << " mm, mesh "
            << 1000 * truth.transpose() << " mm");
    CHECK((built->extents - truth).cwiseAbs().maxCoeff() < 0.002);
  }
}
