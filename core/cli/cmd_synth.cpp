// sortcell synth: rendered Kinect-like scenes with ground truth.
//   sortcell synth --seed N --objects K --out DIR        -> DIR/{scene.pcd, truth.xml, camera.yaml}
//   sortcell synth --world SPEC.yaml [--seed N] --out DIR
//   sortcell synth --dataset A|B|C|D|H --count N --out DIR -> DIR/<set>/scene_<seed>/...
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/render/scene.hpp"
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
};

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
  const int modes =
      (opt.objects ? 1 : 0) + (opt.dataset.empty() ? 0 : 1) + (opt.world.empty() ? 0 : 1);
  if (modes > 1) return user_error("synth: give one of --objects, --dataset and --world");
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
  cmd->callback([opt] { finish(run(*opt)); });
}

}  // namespace sortcell::cli
