#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>

#include "sortcell/calibration/checkerboard.hpp"
#include "sortcell/render/procedural.hpp"
#include "sortcell/render/rasteriser.hpp"
#include "sortcell/render/scene.hpp"

using namespace sortcell;
using calibration::BoardSpec;

namespace {

// A board lying on (or held above) the table, seen by `camera` through the Kinect noise model.
Cloud::Ptr render_board(const BoardSpec& board, const Eigen::Isometry3d& T_robot_board,
                        const Camera& camera, std::uint64_t seed, bool noise = true) {
  scene::WorldBoardSpec spec{board.rows, board.cols, board.square, T_robot_board};
  std::vector<render::Instance> scene = {{std::make_shared<render::Mesh>(render::make_table(
                                              {-2.0f, -2.0f}, {2.0f, 2.0f}, {0.70f, 0.66f, 0.58f})),
                                          Eigen::Isometry3d::Identity(), 1.0, 0}};
  for (auto& b : render::board_instances({spec})) scene.push_back(b);
  render::RenderOptions options;
  options.seed = seed;
  options.noise.enabled = noise;
  auto cloud = render::render(scene, camera, options).cloud;
  if (const char* dump = std::getenv("SORTCELL_TEST_DUMP")) {
    (void)render::write_png(std::string(dump) + "/board_" + std::to_string(seed) + ".png",
                            render::colour_image(*cloud));
  }
  return cloud;
}

Eigen::Isometry3d true_T_camera_board(const Camera& camera, const Eigen::Isometry3d& board) {
  return camera.T_robot_camera.inverse() * board;
}

}  // namespace

TEST_CASE("board geometry: corners about the pattern's centre") {
  const BoardSpec b{7, 10, 0.025};
  CHECK(calibration::corner_position(b, 0, 0).isApprox(Eigen::Vector3d(-0.1, -0.0625, 0)));
  CHECK(calibration::corner_position(b, 5, 8).isApprox(Eigen::Vector3d(0.1, 0.0625, 0)));
  auto parsed = calibration::parse_board("7x10", 0.03);
  REQUIRE(parsed.ok());
  CHECK(parsed->rows == 7);
  CHECK(parsed->cols == 10);
  CHECK_FALSE(calibration::parse_board("7by10", 0.03).ok());
  CHECK_FALSE(calibration::parse_board("7x10x", 0.03).ok());
  CHECK_FALSE(calibration::parse_board("2x10", 0.03).ok());
  CHECK_FALSE(calibration::parse_board("7x10", 0).ok());
}

TEST_CASE("fit_rigid recovers a known transform") {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.1, -0.2, 0.9);
  std::vector<Eigen::Vector3d> from = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0}, {0.1, 0.2, 0.05}};
  std::vector<Eigen::Vector3d> to;
  for (const auto& p : from) to.push_back(t * p);
  const auto fit = calibration::fit_rigid(from, to);
  CHECK(calibration::rotation_error_deg(fit, t) < 1e-6);
  CHECK(calibration::translation_error(fit, t) < 1e-9);
}

TEST_CASE("a board on the table, Kinect noise: its pose within 2 mm and 0.3 deg") {
  const Camera camera = render::default_cell().camera;  // (1.25, 0, 0.75) -> (0.55, 0, 0)
  const BoardSpec board{7, 10, 0.03};
  struct Case {
    double x, y, yaw;
  };
  for (const Case c : {Case{0.55, 0.0, 0.0}, Case{0.5, 0.12, 35.0}, Case{0.62, -0.1, 160.0}}) {
    const auto T_robot_board = scene::pose_from_xyz_rpy(c.x, c.y, 0.0005, 0, 0, c.yaw);
    const auto truth = true_T_camera_board(camera, T_robot_board);
    for (std::uint64_t seed : {1u, 2u}) {
      auto cloud = render_board(board, T_robot_board, camera, seed);
      auto found = calibration::find_board(*cloud, camera.intrinsics, board);
      REQUIRE_MESSAGE(found.ok(), found.message());
      const double rot = calibration::rotation_error_deg(found->T_camera_board, truth);
      const double pos = calibration::translation_error(found->T_camera_board, truth);
      MESSAGE("board at " << c.x << ", " << c.y << ", yaw " << c.yaw << ", seed " << seed << ": "
                          << 1000 * pos << " mm, " << rot << " deg; plane " << found->plane_points
                          << " points, rms " << 1000 * found->plane_rms << " mm; fit rms "
                          << 1000 * found->fit_rms << " mm");
      CHECK(pos < 0.002);
      CHECK(rot < 0.3);
      CHECK_FALSE(found->half_turn_ambiguous);
      CHECK(found->camera_corners.size() == 54);
      CHECK(found->plane_rms < 0.004);
    }
  }
}

TEST_CASE("the camera extrinsic from 4 frames of a board: within 2 mm and 0.3 deg") {
  const Camera camera = render::default_cell().camera;
  const BoardSpec board{7, 10, 0.03};
  for (double yaw : {0.0, 35.0}) {
    const auto T_robot_board = scene::pose_from_xyz_rpy(0.5, 0.05, 0.0005, 0, 0, yaw);
    std::vector<Eigen::Isometry3d> frames;
    for (std::uint64_t seed = 10; seed < 14; ++seed) {
      auto found = calibration::find_board(*render_board(board, T_robot_board, camera, seed),
                                           camera.intrinsics, board);
      REQUIRE_MESSAGE(found.ok(), found.message());
      frames.push_back(calibration::camera_extrinsic(T_robot_board, *found));
    }
    const auto extrinsic = calibration::average_pose(frames);
    const double rot = calibration::rotation_error_deg(extrinsic, camera.T_robot_camera);
    const double pos = calibration::translation_error(extrinsic, camera.T_robot_camera);
    // What matters for picking: table points mapped into the robot frame.
    double table = 0;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.4, 0), Eigen::Vector3d(0.8, 0.4, 0)}) {
      const Eigen::Vector3d in_camera = camera.T_robot_camera.inverse() * p;
      table = std::max(table, (extrinsic * in_camera - p).norm());
    }
    MESSAGE("yaw " << yaw << ": camera " << 1000 * pos << " mm, " << rot
                   << " deg; table corners moved by at most " << 1000 * table << " mm");
    CHECK(pos < 0.002);
    CHECK(rot < 0.3);
    CHECK(table < 0.002);
  }
}

TEST_CASE("a tilted board held in front of the camera, seen from the side") {
  const Camera camera = render::look_at_camera({0.9, 0.5, 0.6}, {0.45, 0.0, 0.15});
  const BoardSpec board{6, 9, 0.025};
  // Held up 0.15 m above the table, its face turned halfway from up towards the camera.
  const Eigen::Vector3d centre(0.45, 0.0, 0.15);
  const Eigen::Vector3d z =
      (Eigen::Vector3d::UnitZ() + (camera.T_robot_camera.translation() - centre).normalized())
          .normalized();
  const Eigen::Vector3d x = Eigen::Vector3d(1, 0.4, 0).cross(z).cross(z).normalized();
  Eigen::Isometry3d T_robot_board = Eigen::Isometry3d::Identity();
  T_robot_board.linear() << x, z.cross(x), z;
  T_robot_board.translation() = centre;
  auto cloud = render_board(board, T_robot_board, camera, 5);
  auto found = calibration::find_board(*cloud, camera.intrinsics, board);
  REQUIRE_MESSAGE(found.ok(), found.message());
  const auto truth = true_T_camera_board(camera, T_robot_board);
  CHECK(calibration::translation_error(found->T_camera_board, truth) < 0.002);
  CHECK(calibration::rotation_error_deg(found->T_camera_board, truth) < 0.3);
  // The ray-plane corners lie on the fitted plane, near their true places.
  for (int n = 0; n < 5 * 8; ++n) {
    const Eigen::Vector3d p = truth * calibration::corner_position(board, n / 8, n % 8);
    CHECK((found->camera_corners[static_cast<std::size_t>(n)] - p).norm() < 0.003);
  }
}

TEST_CASE("a board with rows + cols even is found up to a half turn, and says so") {
  const Camera camera = render::default_cell().camera;
  const BoardSpec board{6, 8, 0.03};
  const auto T_robot_board = scene::pose_from_xyz_rpy(0.55, 0.0, 0.0005, 0, 0, 10);
  auto cloud = render_board(board, T_robot_board, camera, 3, false);
  auto found = calibration::find_board(*cloud, camera.intrinsics, board);
  REQUIRE_MESSAGE(found.ok(), found.message());
  CHECK(found->half_turn_ambiguous);
  const auto truth = true_T_camera_board(camera, T_robot_board);
  const double rot = calibration::rotation_error_deg(found->T_camera_board, truth);
  CHECK((rot < 0.3 || std::abs(rot - 180) < 0.3));
}

TEST_CASE("view poses for modelling: each view's pose in the board frame") {
  auto catalogue = render::ModelCatalogue::open_default();
  REQUIRE_MESSAGE(catalogue.ok(), catalogue.message());
  const BoardSpec board{7, 10, 0.025};
  const scene::WorldBoardSpec spec{7, 10, 0.025,
                                   scene::pose_from_xyz_rpy(0, -0.2, 0.0005, 0, 0, 0)};
  auto views =
      render::render_board_views(**catalogue, "013_apple", "", 1.0, spec, {0, 0}, 4, 0.7, 40.0);
  REQUIRE_MESSAGE(views.ok(), views.message());
  for (const auto& v : *views) {
    auto found = calibration::find_board(*v.cloud, v.camera.intrinsics, board);
    REQUIRE_MESSAGE(found.ok(), found.message());
    const Eigen::Isometry3d truth =
        spec.pose.inverse() * v.camera.T_robot_camera;  // T_board_camera
    const Eigen::Isometry3d got = found->T_camera_board.inverse();
    CHECK(calibration::translation_error(got, truth) < 0.002);
    CHECK(calibration::rotation_error_deg(got, truth) < 0.3);
  }
}

TEST_CASE("what is not a board view is refused with a reason") {
  const Camera camera = render::default_cell().camera;
  const BoardSpec board{7, 10, 0.03};
  SUBCASE("no board in the image") {
    Cloud empty(640, 480);
    for (auto& p : empty) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    auto found = calibration::find_board(empty, camera.intrinsics, board);
    REQUIRE_FALSE(found.ok());
    CHECK(found.message().find("no checkerboard of 7x10 squares") != std::string::npos);
  }
  SUBCASE("the wrong board size") {
    auto cloud =
        render_board({7, 10, 0.03}, scene::pose_from_xyz_rpy(0.55, 0, 0.0005, 0, 0, 0), camera, 1);
    CHECK_FALSE(calibration::find_board(*cloud, camera.intrinsics, {8, 11, 0.03}).ok());
  }
  SUBCASE("an unorganised cloud") {
    Cloud flat(640 * 480, 1);
    auto found = calibration::find_board(flat, camera.intrinsics, board);
    REQUIRE_FALSE(found.ok());
    CHECK(found.message().find("not organised") != std::string::npos);
  }
  SUBCASE("intrinsics of another size") {
    Cloud small(320, 240);
    auto found = calibration::find_board(small, camera.intrinsics, board);
    REQUIRE_FALSE(found.ok());
    CHECK(found.message().find("320x240") != std::string::npos);
  }
  SUBCASE("no depth on the board") {
    auto cloud = render_board(board, scene::pose_from_xyz_rpy(0.55, 0, 0.0005, 0, 0, 0), camera, 1);
    for (auto& p : *cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    // Colours stay: the image still shows the board.
    auto again = render_board(board, scene::pose_from_xyz_rpy(0.55, 0, 0.0005, 0, 0, 0), camera, 1);
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      (*cloud)[i].rgba = (*again)[i].rgba;
    }
    auto found = calibration::find_board(*cloud, camera.intrinsics, board);
    REQUIRE_FALSE(found.ok());
    CHECK(found.message().find("depth returns") != std::string::npos);
  }
}
