// sortcell calibrate: the paper's checkerboard calibration on organised RGB-D frames.
//   sortcell calibrate FRAME.pcd... --board 7x10 --square 0.03
//       prints the board's pose in each frame (T_camera_board, T_board_camera)
//   sortcell calibrate FRAME.pcd... --board 7x10 --square 0.03 --board-pose X Y Z R P Y [--out
//   camera.yaml]
//       the camera extrinsic T_robot_camera from a board at a known pose in the robot frame,
//       averaged over the frames (one static board, several frames)
//   sortcell calibrate --views BUILD.yaml --board 7x10 --square 0.025 --out POSED.yaml
//       fills in each view's pose of a `model build` config from the board in that view
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "sortcell/calibration/checkerboard.hpp"
#include "sortcell/scene/atomic_file.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/world.hpp"

namespace sortcell::cli {
namespace {
namespace fs = std::filesystem;

struct CalibrateOptions {
  std::vector<std::string> frames;
  std::string board = "7x10";
  double square = 0.025;
  std::string camera;
  std::vector<double> board_pose;
  std::string views;
  std::string out;
};

std::string matrix(const Eigen::Isometry3d& t) {
  std::string s = "[";
  for (int i = 0; i < 16; ++i)
    s += fmt::format("{}{:.9g}", i ? ", " : "", t.matrix()(i / 4, i % 4));
  return s + "]";
}

// Intrinsics: --camera, else a camera.yaml beside the first frame, else the Kinect v1's.
Result<Camera> intrinsics_for(const CalibrateOptions& opt, const fs::path& first) {
  fs::path file = opt.camera;
  std::error_code ec;
  if (file.empty() && fs::exists(first.parent_path() / "camera.yaml", ec)) {
    file = first.parent_path() / "camera.yaml";
  }
  if (file.empty()) return Camera{};
  return scene::read_camera_yaml(file);
}

Result<calibration::BoardPose> board_in(const fs::path& frame, const Camera& camera,
                                        const calibration::BoardSpec& board) {
  auto cloud = scene::load_cloud(frame);
  if (!cloud) return cloud.error();
  auto found = calibration::find_board(**cloud, camera.intrinsics, board);
  if (!found) return make_error(frame.string() + ": error: " + found.message());
  return found;
}

void print_board(const fs::path& frame, const calibration::BoardPose& p) {
  std::cout << fmt::format(
      "- frame: {}\n  corners: {}\n  plane_points: {}\n  plane_rms_mm: {:.2f}\n"
      "  fit_rms_mm: {:.2f}\n  T_camera_board: {}\n  T_board_camera: {}\n",
      frame.string(), p.camera_corners.size(), p.plane_points, 1000 * p.plane_rms, 1000 * p.fit_rms,
      matrix(p.T_camera_board), matrix(p.T_camera_board.inverse()));
  if (p.half_turn_ambiguous) {
    std::cout << "  warning: rows + cols is even, so the board's pose is known up to a half "
                 "turn; use a board with rows + cols odd\n";
  }
}

std::string at(const std::string& file, const YAML::Node& node, const std::string& message) {
  return Diagnostic{file, node.Mark().line + 1, node.Mark().column + 1, message}.format();
}

// Every view of a build config gets the pose of its camera in the board frame.
int pose_views(const CalibrateOptions& opt, const calibration::BoardSpec& board) {
  if (opt.out.empty()) return user_error("calibrate: --views needs --out (the posed build config)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(opt.views);
  } catch (const YAML::ParserException& e) {
    return user_error(Diagnostic{opt.views, e.mark.line + 1, e.mark.column + 1, e.msg}.format());
  } catch (const YAML::Exception& e) {
    return user_error(opt.views + ": error: cannot read: " + e.what());
  }
  YAML::Node views = root.IsMap() ? root["views"] : YAML::Node();
  if (!views || !views.IsSequence() || views.size() == 0) {
    return user_error(at(opt.views, root, "expected a build config with a list 'views'"));
  }
  const fs::path base = fs::path(opt.views).parent_path();
  const fs::path out_dir = fs::absolute(opt.out).parent_path();
  std::optional<Camera> camera;
  for (YAML::Node view : views) {
    if (!view.IsMap() || !view["cloud"] || !view["cloud"].IsScalar()) {
      return user_error(at(opt.views, view, "view: expected {cloud: FILE.pcd}"));
    }
    const fs::path given = view["cloud"].Scalar();
    const fs::path cloud = given.is_absolute() ? given : base / given;
    if (!camera) {
      auto c = intrinsics_for(opt, cloud);
      if (!c) return user_error(c.error());
      camera = *c;
    }
    auto found = board_in(cloud, *camera, board);
    if (!found) return user_error(found.error());
    const Eigen::Isometry3d pose = found->T_camera_board.inverse();  // T_board_camera
    YAML::Node numbers(YAML::NodeType::Sequence);
    for (int i = 0; i < 16; ++i) numbers.push_back(pose.matrix()(i / 4, i % 4));
    numbers.SetStyle(YAML::EmitterStyle::Flow);
    view["pose"] = numbers;
    view["cloud"] = fs::relative(fs::absolute(cloud), out_dir).string();
    std::cout << fmt::format("{}: board found, plane rms {:.2f} mm, fit rms {:.2f} mm\n",
                             cloud.string(), 1000 * found->plane_rms, 1000 * found->fit_rms);
  }
  YAML::Emitter emitter;
  emitter << root;
  if (auto s = scene::write_file_atomic(opt.out, std::string(emitter.c_str()) + "\n"); !s) {
    return user_error(s.error());
  }
  std::cout << opt.out << ": " << views.size() << " view poses in the board frame\n";
  return kExitDone;
}

int run(const CalibrateOptions& opt) {
  auto board = calibration::parse_board(opt.board, opt.square);
  if (!board) return user_error(board.error());
  if (!opt.views.empty()) {
    if (!opt.frames.empty() || !opt.board_pose.empty()) {
      return user_error("calibrate: --views takes no frames and no --board-pose");
    }
    return pose_views(opt, *board);
  }
  if (opt.frames.empty()) return user_error("calibrate: give frames (PCD files) or --views");
  auto camera = intrinsics_for(opt, opt.frames.front());
  if (!camera) return user_error(camera.error());

  std::optional<Eigen::Isometry3d> T_robot_board;
  if (!opt.board_pose.empty()) {
    const auto& v = opt.board_pose;
    if (v.size() == 6) {
      T_robot_board = scene::pose_from_xyz_rpy(v[0], v[1], v[2], v[3], v[4], v[5]);
    } else if (v.size() == 16) {
      Eigen::Matrix4d m;
      for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
      const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
      if ((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 ||
          (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
        return user_error("calibrate: --board-pose: the 16 numbers are not a rigid transform");
      }
      T_robot_board = Eigen::Isometry3d(m);
    } else {
      return user_error(
          "calibrate: --board-pose: expected 6 numbers (x y z in m, roll pitch yaw in degrees) "
          "or 16 (a row-major 4x4 T_robot_board)");
    }
  }

  std::vector<Eigen::Isometry3d> extrinsics;
  for (const auto& frame : opt.frames) {
    auto found = board_in(frame, *camera, *board);
    if (!found) return user_error(found.error());
    print_board(frame, *found);
    if (T_robot_board) extrinsics.push_back(calibration::camera_extrinsic(*T_robot_board, *found));
  }
  if (!T_robot_board) {
    if (!opt.out.empty()) return user_error("calibrate: --out needs --board-pose (the extrinsic)");
    return kExitDone;
  }
  Camera result = *camera;
  result.T_robot_camera = calibration::average_pose(extrinsics);
  double spread = 0;
  for (const auto& e : extrinsics)
    spread = std::max(spread, calibration::translation_error(e, result.T_robot_camera));
  std::cout << fmt::format(
      "T_robot_camera: {}\n# from {} frame(s), largest deviation of one frame {:.2f} mm\n",
      matrix(result.T_robot_camera), extrinsics.size(), 1000 * spread);
  if (!opt.out.empty()) {
    if (auto s = scene::write_camera_yaml(opt.out, result); !s) return user_error(s.error());
    std::cout << opt.out << ": written\n";
  }
  return kExitDone;
}

}  // namespace

void add_calibrate_command(CLI::App& root) {
  auto opt = std::make_shared<CalibrateOptions>();
  auto* cmd = root.add_subcommand(
      "calibrate",
      "Find a checkerboard in organised RGB-D frames: its pose, the camera extrinsic, or the "
      "view poses of a model build config");
  cmd->add_option("FRAMES", opt->frames, "Organised PCD frames showing the board")
      ->check(CLI::ExistingFile);
  cmd->add_option("--board", opt->board, "Squares of the board, ROWSxCOLS (rows + cols odd)")
      ->capture_default_str();
  cmd->add_option("--square", opt->square, "Side of a square (m)")->capture_default_str();
  cmd->add_option("--camera", opt->camera,
                  "camera.yaml with the intrinsics (default: camera.yaml beside the first frame, "
                  "else the Kinect v1's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--board-pose", opt->board_pose,
                  "The board's pose in the robot frame: x y z roll pitch yaw (m, degrees) or 16 "
                  "numbers; gives the camera extrinsic")
      ->expected(6, 16);
  cmd->add_option("--views", opt->views,
                  "A model build config: each view's pose is found from the board in it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out,
                  "With --board-pose: camera.yaml to write; with --views: the posed config");
  cmd->callback([opt] { finish(run(*opt)); });
}

}  // namespace sortcell::cli
