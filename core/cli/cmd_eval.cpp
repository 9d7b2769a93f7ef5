// sortcell eval --config CFG --truth DIR... [--verbose] [--limit N]
// Runs the cell's recogniser over scenes with ground truth and prints a
// Table-4-style table per dataset. A DIR is a scene (scene.pcd, truth.xml,
// camera.yaml), a dataset (scene folders) or a folder of datasets (DIR/<set>/scene_*).
// Times are pipeline times: file loading is excluded. Beside wall time the table
// gives the process CPU time of each recognition (all threads), which another
// process's load on the machine does not inflate.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/perception/evaluation.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace sortcell::cli {
namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::string config;
  std::vector<std::string> truth;
  bool verbose = false;
  int limit = 0;
  double min_visible = 0.0;
};

bool is_scene(const fs::path& dir) {
  return fs::exists(dir / "scene.pcd") && fs::exists(dir / "truth.xml");
}

std::vector<fs::path> sorted_subdirs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// (dataset name, its scene folders) for one --truth argument.
Result<std::vector<std::pair<std::string, std::vector<fs::path>>>> datasets_of(
    const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return make_error(dir.string() + ": error: not a folder");
  std::vector<std::pair<std::string, std::vector<fs::path>>> out;
  const auto name = [](const fs::path& p) {
    return fs::absolute(p).lexically_normal().filename().string();
  };
  if (is_scene(dir)) return decltype(out){{name(dir.parent_path()), {dir}}};
  std::vector<fs::path> scenes;
  for (const auto& sub : sorted_subdirs(dir)) {
    if (is_scene(sub)) {
      scenes.push_back(sub);
      continue;
    }
    std::vector<fs::path> inner;
    for (const auto& s : sorted_subdirs(sub))
      if (is_scene(s)) inner.push_back(s);
    if (!inner.empty()) out.emplace_back(sub.filename().string(), std::move(inner));
  }
  if (!scenes.empty()) out.insert(out.begin(), {name(dir), std::move(scenes)});
  if (out.empty())
    return make_error(dir.string() + ": error: no scene folders (scene.pcd + truth.xml) found");
  return out;
}

int run(const EvalOptions& opt) {
  auto config = kernel::load_cell_config(opt.config);
  if (!config) return user_error(config.error());
  auto cell = kernel::Cell::open(std::move(*config));
  if (!cell) return user_error(cell.error());
  auto recogniser = (*cell)->get<Recogniser>("recogniser");
  if (!recogniser) return user_error(recogniser.error());

  std::vector<perception::DatasetSummary> summaries;
  for (const auto& arg : opt.truth) {
    auto sets = datasets_of(arg);
    if (!sets) return user_error(sets.error());
    for (const auto& [name, scenes] : *sets) {
      perception::DatasetAccumulator acc(name);
      int n = 0;
      for (const auto& dir : scenes) {
        if (opt.limit > 0 && n++ >= opt.limit) break;
        Frame frame;
        frame.camera = (*cell)->geometry().camera;
        if (fs::exists(dir / "camera.yaml")) {
          auto camera = scene::read_camera_yaml(dir / "camera.yaml");
          if (!camera) return user_error(camera.error());
          frame.camera = *camera;
        }
        auto cloud = scene::load_cloud(dir / "scene.pcd");
        if (!cloud) return user_error(cloud.error());
        auto truth = scene::read_semantic_map(dir / "truth.xml");
        if (!truth) return user_error(truth.error());
        frame.cloud = *cloud;
        frame.origin = (dir / "scene.pcd").string();
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        auto result = (*recogniser)->recognise(frame);
        const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (!result) return user_error(frame.origin + ": " + result.message());
        SemanticMap found;
        found.objects = result->objects;
        perception::EvalOptions scoring;
        scoring.min_visible = opt.min_visible;
        const auto score = perception::score_scene(found, *truth, scoring);
        acc.add(score, ms, result->stage_ms, cpu_ms);
        if (opt.verbose)
          for (const auto& note : score.notes) std::cerr << dir.string() << ": " << note << '\n';
      }
      summaries.push_back(acc.summary());
    }
  }
  std::cout << "recogniser: " << (*cell)->config().plugins.at("recogniser").plugin
            << "  config: " << opt.config << '\n'
            << perception::format_table(summaries);
  return kExitDone;
}

}  // namespace

void add_eval_command(CLI::App& root) {
  auto opt = std::make_shared<EvalOptions>();
  opt->config = default_config_option();
  auto* cmd = root.add_subcommand("eval", "Score the cell's recogniser on scenes with truth.xml");
  cmd->add_option("--config", opt->config, "Cell config")->check(CLI::ExistingFile);
  cmd->add_option("--truth", opt->truth, "Scene, dataset or datasets folder(s)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--verbose", opt->verbose, "List every miss and false recognition on stderr");
  cmd->add_option("--limit", opt->limit, "At most N scenes per dataset (0 = all)");
  cmd->add_option("--min-visible", opt->min_visible,
                  "Do not count truth objects seen less than this fraction (truth.xml's "
                  "\"visible\", written by synth; 0 = count all)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([opt] { finish(run(*opt)); });
}

}  // namespace sortcell::cli
