// sortcell synth: rendered Kinect-like scenes with ground truth.
//   sortcell synth --seed N --objects K --out DIR        -> DIR/{scene.pcd, truth.xml, camera.yaml}
//   sortcell synth --world SPEC.yaml [--seed N] --out DIR
//   sortcell synth --dataset A|B|C|D|H --count N --out DIR -> DIR/<set>/scene_<seed>/...
//   sortcell synth --model-views ID [--views N] --out DIR    -> views of one model beside a
//       checkerboard for `sortcell calibrate --views` and `sortcell model build`
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/world.hpp"

namespace sortcell::cli {
namespace {

struct SynthOptions {
  std::uint64_t seed = 1;
  std::optional<int> objects;
  std::string dataset;
  int count = 10;
  std::string world;
  std::string out;
  std::string config;
  std::string assets;
  bool no_noise = false;
  bool preview = false;
  // --model-views
  std::string model_views;
  int views = 8;
  std::string colour;
  double scale = 1.0;
  bool asymmetric = false;
  bool size_classes = false;
};

std::string yaml_matrix(const Eigen::Isometry3d& t) {
  std::string s = "[";
  for (int i = 0; i < 16; ++i)
    s += fmt::format("{}{:.9g}", i ? ", " : "", t.matrix()(i / 4, i % 4));
  return s + "]";
}

// Views of one model for the offline modelling, as the paper takes them: the object on a
// table beside a checkerboard (7x10 squares of 25 mm), cameras circling both. Writes
// view_<k>.pcd, camera.yaml (the intrinsics), views_truth.yaml (each camera's true pose in
// the board frame) and build.yaml (the model's identity and the views with those poses;
// `sortcell calibrate --views` replaces them by the poses found from the board).
int write_model_views(const SynthOptions& opt, const render::ModelCatalogue& catalogue) {
  const render::ModelInfo* info = catalogue.info(opt.model_views);
  if (!info) {
    std::string known;
    for (const auto& m : catalogue.models()) known += (known.empty() ? "" : ", ") + m.model;
    return user_error("synth: --model-views: no model '" + opt.model_views + "' (known: " + known +
                      ")");
  }
  if (opt.views < 2 || opt.views > 64) return user_error("synth: --views must be from 2 to 64");
  if (!(opt.scale > 0.1 && opt.scale < 10)) return user_error("synth: --scale must be 0.1 to 10");
  const scene::WorldBoardSpec board{7, 10, 0.025,
                                    scene::pose_from_xyz_rpy(0.0, -0.27, 0.0005, 0, 0, 0)};
  render::RenderOptions options;
  options.noise.enabled = !opt.no_noise;
  options.seed = opt.seed;
  auto views = render::render_board_views(catalogue, opt.model_views, opt.colour, opt.scale, board,
                                          {0, 0}, opt.views, 0.7, 40.0, options);
  if (!views) return user_error(views.error());
  auto box = catalogue.box(opt.model_views);
  if (!box) return user_error(box.error());
  const std::filesystem::path out = opt.out;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return user_error(out.string() + ": error: cannot create folder: " + ec.message());
  const Eigen::Isometry3d board_from_table = board.pose.inverse();
  std::string truth = "views:\n", listed;
  for (std::size_t k = 0; k < views->size(); ++k) {
    const auto name = fmt::format("view_{}.pcd", k);
    if (auto s = scene::save_cloud_binary(out / name, *(*views)[k].cloud); !s)
      return user_error(s.error());
    const auto pose = yaml_matrix(board_from_table * (*views)[k].camera.T_robot_camera);
    truth += fmt::format("  - {{cloud: {}, T_board_camera: {}}}\n", name, pose);
    listed += fmt::format("  - {{cloud: {}, pose: {}}}\n", name, pose);
  }
  Camera intrinsics;
  intrinsics.intrinsics = (*views)[0].camera.intrinsics;
  if (auto s = scene::write_camera_yaml(out / "camera.yaml", intrinsics); !s)
    return user_error(s.error());
  std::ofstream(out / "views_truth.yaml") << truth;
  const std::string colour = opt.colour.empty() ? info->colour : opt.colour;
  const Eigen::Vector3d centre = opt.scale * box->center().cast<double>();
  const Eigen::Vector3d hint = board_from_table * centre;
  std::string identity = fmt::format(
      "# {} {} ({}), {} views beside a 7x10 checkerboard of 25 mm squares (sortcell synth "
      "--model-views); common frame: the board's\nid: {}\ncategory: {}\nname: {}\ncolour: {}\n"
      "shape: {}\nsymmetric: {}\nobject_hint: [{:.4f}, {:.4f}, {:.4f}]\n",
      colour, info->name, opt.model_views, views->size(), opt.model_views, info->category,
      info->name, colour, info->shape, opt.asymmetric ? "false" : "true", hint.x(), hint.y(),
      hint.z());
  if (opt.size_classes) {
    // The renderer's big and small variants are scaled by kBigScale and kSmallScale: the
    // classes split halfway between them and the model's own size.
    const double largest = opt.scale * box->sizes().maxCoeff();
    identity += fmt::format("size_classes: {{small: [0, {:.4f}], big: [{:.4f}, 10]}}\n",
                            largest * 0.5 * (render::kSmallScale + 1.0),
                            largest * 0.5 * (render::kBigScale + 1.0));
  }
  identity += fmt::format("extra: {{source: \"{} rendered views beside a checkerboard\"}}\n",
                          views->size());
  std::ofstream(out / "build.yaml") << identity << "views:\n" << listed;
  std::cout << out.string() << ": " << views->size() << " views of " << opt.model_views << "\n";
  return kExitDone;
}

int write_one(const scene::WorldSpec& spec, const render::PlacementOptions& placement,
              std::uint64_t seed, const CellGeometry& cell, const render::ModelCatalogue& catalogue,
              const SynthOptions& opt, const std::filesystem::path& dir) {
  render::RenderOptions options;
  options.noise.enabled = !opt.no_noise;
  auto scene = render::synthesise(spec, cell, seed, catalogue, placement, options);
  if (!scene) return user_error(scene.error());
  if (auto s = render::write_scene(dir, *scene); !s) return user_error(s.error());
  if (opt.preview) {
    if (auto s = render::write_png(dir / "scene.png", render::colour_image(*scene->cloud)); !s) {
      return user_error(s.error());
    }
  }
  std::size_t objects = 0;
  for (const auto& o : scene->truth.objects) objects += o.category != "container";
  std::cout << dir.string() << ": " << objects << " objects, seed " << seed << "\n";
  return kExitDone;
}

int run(const SynthOptions& opt) {
  const int modes = (opt.objects ? 1 : 0) + (opt.dataset.empty() ? 0 : 1) +
                    (opt.world.empty() ? 0 : 1) + (opt.model_views.empty() ? 0 : 1);
  if (modes > 1) {
    return user_error("synth: give one of --objects, --dataset, --world and --model-views");
  }
  CellGeometry cell = render::default_cell();
  if (!opt.config.empty()) {
    auto config = kernel::load_cell_config(opt.config, false);
    if (!config) return user_error(config.error());
    cell = render::complete_cell(config->geometry);
  }
  auto catalogue = opt.assets.empty() ? render::ModelCatalogue::open_default()
                                      : render::ModelCatalogue::open(opt.assets);
  if (!catalogue) return user_error(catalogue.error());
  const std::filesystem::path out = opt.out;
  if (!opt.model_views.empty()) return write_model_views(opt, **catalogue);

  if (!opt.dataset.empty()) {
    if (opt.count < 1) return user_error("synth: --count must be at least 1");
    for (int i = 0; i < opt.count; ++i) {
      const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(i);
      auto spec = render::dataset_spec(opt.dataset, seed, **catalogue);
      if (!spec) return user_error(spec.error());
      const auto dir = out / opt.dataset / ("scene_" + std::to_string(seed));
      if (int code = write_one(*spec, render::dataset_placement(opt.dataset), seed, cell,
                               **catalogue, opt, dir)) {
        return code;
      }
    }
    return kExitDone;
  }
  if (!opt.world.empty()) {
    auto spec = scene::read_world_spec(opt.world);
    if (!spec) return user_error(spec.error());
    const std::uint64_t seed = spec->seed.value_or(opt.seed);
    return write_one(*spec, {}, seed, cell, **catalogue, opt, out);
  }
  const int k = opt.objects.value_or(3);
  if (k < 0 || k > 20) return user_error("synth: --objects must be between 0 and 20");
  return write_one(render::random_fruit_spec(k, opt.seed, **catalogue), {}, opt.seed, cell,
                   **catalogue, opt, out);
}

}  // namespace

void add_synth_command(CLI::App& root) {
  auto opt = std::make_shared<SynthOptions>();
  auto* cmd = root.add_subcommand(
      "synth", "Render Kinect v1-like scenes of the YCB fruit with ground truth (truth.xml)");
  cmd->add_option("--seed", opt->seed, "Seed of the scene (of the first scene with --dataset)");
  cmd->add_option("--objects", opt->objects, "Number of fruit drawn from the model catalogue");
  cmd->add_option("--dataset", opt->dataset,
                  "A, B, C, D: 1, 3, 5, 7 fruit apart; H: the hard set (piles, tilt, distractors)")
      ->check(CLI::IsMember({"A", "B", "C", "D", "H"}));
  cmd->add_option("--count", opt->count, "Scenes per dataset (seeds SEED .. SEED+COUNT-1)");
  cmd->add_option("--world", opt->world, "World spec YAML (objects, destinations, seed)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--config", opt->config, "Cell config whose table, slots and camera to use")
      ->check(CLI::ExistingFile);
  cmd->add_option("--assets", opt->assets, "Asset folder (default: the bundled configs/assets)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--no-noise", opt->no_noise, "Render the ideal depth and colour (no sensor model)");
  cmd->add_flag("--preview", opt->preview, "Also write the colour image as scene.png");
  cmd->add_option("--model-views", opt->model_views,
                  "Model id: render views of it beside a checkerboard for object modelling");
  cmd->add_option("--views", opt->views, "With --model-views: how many views")
      ->capture_default_str();
  cmd->add_option("--colour", opt->colour, "With --model-views: paint the model in this colour");
  cmd->add_option("--scale", opt->scale, "With --model-views: scale of the model");
  cmd->add_flag("--asymmetric", opt->asymmetric,
                "With --model-views: the model's rotation about z matters (build.yaml)");
  cmd->add_flag("--size-classes", opt->size_classes,
                "With --model-views: write big/small size classes into build.yaml");
  cmd->callback([opt] { finish(run(*opt)); });
}

}  // namespace sortcell::cli
