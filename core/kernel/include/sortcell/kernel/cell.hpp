// A cell: its configuration (one YAML file), its kernel services, and its
// plugin instances. Private to the kernel (CLI, session, tests); plugins never
// include this.
#pragma once

#include <yaml-cpp/yaml.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sortcell/plugin.hpp"
#include "sortcell/plugin_library.hpp"
#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::kernel {

// The roles a cell config fills, each served by one plugin of one interface.
struct Role {
  const char* key;           // YAML key under `plugins:`
  const char* interface_id;  // e.g. sortcell.Recogniser
};
const std::vector<Role>& roles();

struct PluginChoice {
  std::string role;    // scene_source, recogniser, speech, rule_matcher, language, joint_bus
  std::string plugin;  // plugin name
  std::filesystem::path library;  // explicit library path, empty = search
  YAML::Node params;              // validated when the plugin is loaded
  int line = 0, column = 0;
};

struct CellConfig {
  std::filesystem::path file;  // absolute path of the YAML
  CellGeometry geometry;
  std::map<std::string, PluginChoice> plugins;  // by role
  std::filesystem::path world;                  // default world spec (simulated cells)
  std::filesystem::path state_dir;              // persistent state
  std::filesystem::path cache_dir;              // caches
  bool allow_untrusted_plugins = false;
  std::string language = "en";
  YAML::Node root;  // the whole document, for kernel sections
};

// Reads and checks a cell config. Every problem of the file is reported at
// once, one `FILE:LINE:COL: error: message` per line of the Error.
// With load_plugins, each plugin is found and its parameters validated too.
Result<CellConfig> load_cell_config(const std::filesystem::path& file, bool check_plugins = true);

// The default config: configs/fruit_cell.yaml of the source tree or the install.
std::filesystem::path default_config_path(const std::string& name = "fruit_cell.yaml");

struct CellOptions {
  bool simulated_clock = true;                        // tests, evaluations and the simulator
  std::optional<std::filesystem::path> state_dir;     // overrides the config's
  std::map<std::string, YAML::Node> param_overrides;  // role -> extra params (e.g. a script)
};

class Cell {
 public:
  static Result<std::unique_ptr<Cell>> open(CellConfig config, CellOptions options = {});
  ~Cell();
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  // The configured plugin of a role, created and configured on first use.
  template <class I>
  Result<std::shared_ptr<I>> get(const std::string& role) {
    auto plugin = get_plugin(role, I::kInterfaceId);
    if (!plugin) return plugin.error();
    return std::static_pointer_cast<I>(*plugin);
  }
  bool has(const std::string& role) const;

  const CellConfig& config() const { return config_; }
  const CellGeometry& geometry() const { return config_.geometry; }
  Clock& clock() { return *clock_; }
  World* world();            // null unless the cell is simulated
  Kinematics* kinematics();  // null unless the cell has an arm
  FaultInjector& faults();
  std::atomic<bool>& stop_flag() { return stop_; }
  const std::filesystem::path& state_dir() const { return state_dir_; }

 private:
  Cell() = default;
  Result<std::shared_ptr<Plugin>> get_plugin(const std::string& role, const char* interface_id);

  struct Services;
  CellConfig config_;
  CellOptions options_;
  std::filesystem::path state_dir_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<Services> services_;
  std::atomic<bool> stop_{false};
  std::map<std::string, std::shared_ptr<Plugin>> instances_;
};

}  // namespace sortcell::kernel

namespace sortcell::kernel {
// A logger that writes where the kernel's default logger writes, named `name`
// (one registry in the process: spdlog is a shared library).
std::shared_ptr<spdlog::logger> make_logger(const std::string& name);
}  // namespace sortcell::kernel
