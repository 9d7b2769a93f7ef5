// sortcell model build CONFIG.yaml --out DIR: the offline object modelling step.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "sortcell/scene/model_builder.hpp"

namespace sortcell::cli {

void add_model_command(CLI::App& root) {
  auto* model = root.add_subcommand("model", "Build object models for the recognisers");
  model->require_subcommand(1);
  auto* build = model->add_subcommand(
      "build", "Build a model folder (model.yaml + cloud.pcd) from posed views of one object");
  struct Options {
    std::string config, out;
    bool force = false;
  };
  auto opt = std::make_shared<Options>();
  build->add_option("CONFIG", opt->config, "Build config (YAML: identity, views with poses)")
      ->required();
  build->add_option("--out", opt->out, "Model folder to write")->required();
  build->add_flag("--force", opt->force, "Replace a model already in --out");
  build->callback([opt] {
    const std::filesystem::path out = opt->out;
    std::error_code ec;
    if (!opt->force && std::filesystem::exists(out / "model.yaml", ec)) {
      finish(user_error(out.string() + ": error: a model is already there (use --force to replace it)"));
      return;
    }
    auto config = scene::read_model_build_config(opt->config);
    if (!config) {
      finish(user_error(config.error()));
      return;
    }
    scene::ModelBuildReport report;
    auto built = scene::build_model(*config, &report);
    if (!built) {
      finish(user_error(built.error()));
      return;
    }
    if (auto written = scene::write_model(*built, out); !written) {
      finish(user_error(written.error()));
      return;
    }
    for (const auto& v : report.views) {
      std::cout << fmt::format("{}: {} points, object {} points{}\n", v.cloud.filename().string(),
                               v.input_points, v.object_points,
                               v.icp_shift.isZero() ? ""
                                                    : fmt::format(", ICP moved it {:.1f} mm",
                                                                  1000 * v.icp_shift.norm()));
    }
    const auto& e = built->extents;
    std::cout << fmt::format(
        "model {} ({} {}): {} points, size {:.1f} x {:.1f} x {:.1f} mm -> {}\n", built->id,
        built->colour, built->name, report.model_points, 1000 * e.x(), 1000 * e.y(), 1000 * e.z(),
        out.string());
    finish(kExitDone);
  });
}

}  // namespace sortcell::cli
