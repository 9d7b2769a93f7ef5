#include "sortcell/kernel/cell.hpp"

#include <spdlog/spdlog.h>

#include "sortcell/kernel/faults.hpp"
#include "sortcell/kernel/loader.hpp"

#include "sortcell/kinematics/arm.hpp"
#include "sortcell/program/safety.hpp"
#include "sortcell/scene/world.hpp"

namespace sortcell::kernel {
namespace fs = std::filesystem;

struct Cell::Services {
  std::unique_ptr<Kinematics> kinematics;
  std::unique_ptr<World> world;
  ArmedFaults faults{ArmedFaults::from_environment()};
};

Cell::~Cell() {
  // Plugins first (they may use the services), in reverse order of creation is
  // not needed: each holds only services, never another plugin.
  for (auto& [role, plugin] : instances_) plugin->shutdown();
  instances_.clear();
}

Result<std::unique_ptr<Cell>> Cell::open(CellConfig config, CellOptions options) {
  std::unique_ptr<Cell> cell(new Cell());
  cell->config_ = std::move(config);
  cell->options_ = std::move(options);
  cell->state_dir_ = cell->options_.state_dir.value_or(cell->config_.state_dir);
  std::error_code ec;
  fs::create_directories(cell->state_dir_, ec);
  if (ec)
    return make_error("cannot create the state folder " + cell->state_dir_.string() + ": " + ec.message());
  if (cell->options_.simulated_clock) {
    cell->clock_ = std::make_unique<SimulatedClock>();
  } else {
    cell->clock_ = make_real_clock();
  }
  cell->services_ = std::make_unique<Services>();
  return cell;
}

bool Cell::has(const std::string& role) const { return config_.plugins.count(role) > 0; }

FaultInjector& Cell::faults() { return services_->faults; }

Kinematics* Cell::kinematics() {
  if (!services_->kinematics && !config_.geometry.arm_description.empty()) {
    // The acceleration limits of cell.limits (URDF has none); the config check read them already.
    auto limits = program::read_cell_limits(config_.root, config_.file.string());
    auto arm = kinematics::load_arm(config_.geometry.arm_description, "base_link", "tool0",
                                    limits ? limits->accelerations : std::vector<double>{});
    if (!arm) {
      spdlog::error("{}", arm.message());
      return nullptr;
    }
    services_->kinematics = std::move(*arm);
  }
  return services_->kinematics.get();
}

World* Cell::world() {
  // Only a simulated cell (one that names its world spec) has a world.
  if (!services_->world && !config_.world.empty()) {
    auto world = scene::SimWorld::open(state_dir_, config_.geometry);
    if (!world) {
      spdlog::error("{}", world.message());
      return nullptr;
    }
    services_->world = std::move(*world);
  }
  return services_->world.get();
}

Result<std::shared_ptr<Plugin>> Cell::get_plugin(const std::string& role, const char* interface_id) {
  if (auto it = instances_.find(role); it != instances_.end()) return it->second;
  auto choice_it = config_.plugins.find(role);
  if (choice_it == config_.plugins.end())
    return make_error(config_.file.string() + ": error: no plugin configured for '" + role + "'");
  const PluginChoice& choice = choice_it->second;
  const std::string where = config_.file.string() + ":" + std::to_string(choice.line) + ":" +
                            std::to_string(choice.column) + ": error: plugins." + role + ": ";

  auto lib = find_plugin(choice.plugin, choice.library,
                         default_search_policy(config_.allow_untrusted_plugins));
  if (!lib) return make_error(where + lib.message());

  YAML::Node params = choice.params ? YAML::Clone(choice.params) : YAML::Node(YAML::NodeType::Map);
  if (auto o = options_.param_overrides.find(role); o != options_.param_overrides.end()) {
    for (const auto& kv : o->second) params[kv.first.Scalar()] = kv.second;
  }
  auto checked = validate_params(params, (*lib)->info().parameters, config_.file.string(),
                                 choice.plugin, config_.file.parent_path());
  if (!checked.ok()) return to_error(checked.problems);
  // create_checked refuses a plugin of another interface, naming both.
  auto plugin = (*lib)->create_checked(interface_id, (*lib)->info().interface_version);
  if (!plugin) return make_error(where + plugin.message());

  Context ctx;
  ctx.instance_name = role;
  ctx.logger = make_logger(role + "." + choice.plugin);
  ctx.clock = clock_.get();
  ctx.cell = &config_.geometry;
  ctx.kinematics = kinematics();
  ctx.world = world();
  ctx.faults = &services_->faults;
  ctx.stop_requested = &stop_;
  ctx.state_dir = state_dir_;
  ctx.cache_dir = config_.cache_dir;
  if (auto status = (*plugin)->configure(ctx, checked.params); !status)
    return make_error(where + status.message());
  instances_[role] = *plugin;
  return *plugin;
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto parent = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>(name, parent->sinks().begin(), parent->sinks().end());
  logger->set_level(parent->level());
  spdlog::register_logger(logger);
  return logger;
}

}  // namespace sortcell::kernel
