// sortcell recognise --config CFG [--camera CAMERA.yaml] SCENE.pcd [--out MAP.xml]
//                    [--timings] [--image OUT.png]
// Runs the cell's recogniser on one cloud file and prints (or writes) the semantic
// map, the cell's containers included.
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "recognition_image.hpp"
#include "recognition_support.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/render/mesh.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace sortcell::cli {
namespace {

struct RecogniseOptions {
  std::string config, camera, scene, out, image;
  bool timings = false;
};

// The frame's colour image with what was recognised drawn on it.
Status write_overlay(const std::string& path, const Frame& frame, const SemanticMap& map) {
  render::Image image = render::colour_image(*frame.cloud);
  if (image.width == 0) return make_error(path + ": the cloud has no image grid to draw");
  draw_recognition(image, frame.camera, map);
  return render::write_png(path, image);
}

int run(const RecogniseOptions& opt) {
  auto config = kernel::load_cell_config(opt.config);
  if (!config) return user_error(config.error());
  auto cell = kernel::Cell::open(std::move(*config));
  if (!cell) return user_error(cell.error());
  auto recogniser = (*cell)->get<Recogniser>("recogniser");
  if (!recogniser) return user_error(recogniser.error());

  Frame frame;
  frame.camera = (*cell)->geometry().camera;
  if (!opt.camera.empty()) {
    auto camera = scene::read_camera_yaml(opt.camera);
    if (!camera) return user_error(camera.error());
    frame.camera = *camera;
  }
  auto cloud = scene::load_cloud(opt.scene);
  if (!cloud) return user_error(cloud.error());
  frame.cloud = *cloud;
  frame.origin = opt.scene;
  frame.stamp = (*cell)->clock().now();

  const auto t0 = std::chrono::steady_clock::now();
  auto result = (*recogniser)->recognise(frame);
  const double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!result) return user_error(result.error());

  SemanticMap map;
  map.stamp = frame.stamp;
  map.objects = result->objects;
  auto containers = cell_containers(**cell);
  if (!containers) return user_error(containers.error());
  add_containers(map, *containers);

  if (opt.timings) std::cerr << timings_json(result->stage_ms, total) << '\n';
  if (!opt.image.empty()) {
    auto status = write_overlay(opt.image, frame, map);
    if (!status) return user_error(status.error());
  }
  if (opt.out.empty()) {
    std::cout << scene::format_semantic_map(map);
  } else {
    auto status = scene::write_semantic_map(opt.out, map);
    if (!status) return user_error(status.error());
  }
  return kExitDone;
}

}  // namespace

void add_recognise_command(CLI::App& root) {
  auto opt = std::make_shared<RecogniseOptions>();
  opt->config = default_config_option();
  auto* cmd = root.add_subcommand("recognise", "Recognise the objects of one scene cloud");
  cmd->add_option("--config", opt->config, "Cell config")->check(CLI::ExistingFile);
  cmd->add_option("--camera", opt->camera, "camera.yaml (wins over the config's camera)")
      ->check(CLI::ExistingFile);
  cmd->add_option("SCENE", opt->scene, "Scene cloud (PCD or PLY)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Write the semantic map here instead of stdout");
  cmd->add_flag("--timings", opt->timings, "Print per-stage milliseconds as JSON on stderr");
  cmd->add_option("--image", opt->image, "Draw boxes, axes and labels on the colour image (PNG)");
  cmd->callback([opt] { finish(run(*opt)); });
}

}  // namespace sortcell::cli
