// The cell config: one YAML file naming a plugin per role and the cell's geometry.
#include <cstdlib>
#include <fstream>
#include <set>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/loader.hpp"

#include "sortcell/program/safety.hpp"
#include "sortcell/scene/camera_io.hpp"

namespace sortcell::kernel {
namespace fs = std::filesystem;

const std::vector<Role>& roles() {
  static const std::vector<Role> all = {
      {"scene_source", "sortcell.SceneSource"},   {"recogniser", "sortcell.Recogniser"},
      {"speech", "sortcell.SpeechIO"},            {"rule_matcher", "sortcell.RuleMatcher"},
      {"language", "sortcell.LanguageBackend"},   {"joint_bus", "sortcell.JointBus"},
  };
  return all;
}

fs::path default_config_path(const std::string& name) {
  // The source tree's configs/ when run from a build tree, else the install's share/.
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& dir : {fs::path(SORTCELL_SOURCE_CONFIG_DIR), exe_dir / ".." / "share" / "sortcell" / "configs"}) {
    if (fs::exists(dir / name, ec)) return fs::weakly_canonical(dir / name);
  }
  return fs::path(SORTCELL_SOURCE_CONFIG_DIR) / name;
}

namespace {

// Collects every problem of one file, each at its node's line and column.
class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  void error(const YAML::Node& node, std::string message) {
    const YAML::Mark m = node.Mark();
    add({file_, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, std::move(message)});
  }
  void error(const YAML::Mark& m, std::string message) {
    add({file_, m.line + 1, m.column + 1, std::move(message)});
  }
  void add(const Diagnostic& d) { problems_.push_back(d.format()); }
  void add(const std::vector<Diagnostic>& more) {
    for (const auto& d : more) add(d);
  }
  // A message that already names its own file (an included camera.yaml).
  void add_text(std::string message) { problems_.push_back(std::move(message)); }

  // Reports keys of `map` that are not in `known`.
  void keys(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) {
    if (!map.IsMap()) return;
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) {
        std::string names;
        for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
        error(kv.first, "unknown key '" + key + "' in " + where + " (known: " + names + ")");
      }
    }
  }

  std::optional<Eigen::Vector3d> vec3(const YAML::Node& node, const std::string& what) {
    if (!node.IsSequence() || node.size() != 3) {
      error(node, what + ": expected a list of 3 numbers [x, y, z]");
      return std::nullopt;
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      auto d = number(node[i], what);
      if (!d) return std::nullopt;
      v[i] = *d;
    }
    return v;
  }

  std::optional<double> number(const YAML::Node& node, const std::string& what) {
    try {
      if (node.IsScalar()) return node.as<double>();
    } catch (const YAML::Exception&) {
    }
    error(node, what + ": expected a number");
    return std::nullopt;
  }

  std::optional<std::string> string(const YAML::Node& node, const std::string& what) {
    if (node.IsScalar()) return node.Scalar();
    error(node, what + ": expected a string");
    return std::nullopt;
  }

  bool ok() const { return problems_.empty(); }
  Error as_error() const {
    std::string text;
    for (const auto& p : problems_) text.append(text.empty() ? "" : "\n").append(p);
    return make_error(text);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> problems_;
};

fs::path resolve(const fs::path& base, const std::string& p) {
  fs::path path(p);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}

fs::path xdg_dir(const char* env, const char* fallback) {
  if (const char* v = std::getenv(env); v && *v) return fs::path(v) / "sortcell";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : "/tmp") / fallback / "sortcell";
}

void read_camera(Checker& check, const YAML::Node& node, const fs::path& base, Camera& camera) {
  if (node.IsScalar()) {
    const fs::path file = resolve(base, node.Scalar());
    std::error_code ec;
    if (!fs::exists(file, ec)) {  // named at the config's line, like cell.arm and cell.world
      check.error(node, "cell.camera: file " + file.string() + " does not exist");
      return;
    }
    auto cam = scene::read_camera_yaml(file);
    if (cam) camera = *cam; else check.add_text(cam.message());
    return;
  }
  auto cam = scene::parse_camera(node, check.file());
  if (cam) camera = *cam; else check.add_text(cam.message());
}

void read_cell(Checker& check, const YAML::Node& cell, const fs::path& base, CellConfig& out) {
  if (!cell.IsMap()) {
    check.error(cell, "'cell' must be a map (name, camera, table, slots, arm, home, safe_height, world)");
    return;
  }
  check.keys(cell, {"name", "language", "viewpoint", "camera", "table", "slots", "arm", "home",
                    "safe_height", "world", "limits"},
             "cell");
  CellGeometry& g = out.geometry;
  if (cell["name"]) g.robot_name = check.string(cell["name"], "cell.name").value_or(g.robot_name);
  if (cell["language"]) {
    out.language = check.string(cell["language"], "cell.language").value_or("en");
    if (out.language != "en" && out.language != "zh")
      check.error(cell["language"], "cell.language: expected en or zh");
  }
  if (cell["viewpoint"]) {
    g.viewpoint = check.string(cell["viewpoint"], "cell.viewpoint").value_or("robot");
    if (g.viewpoint != "robot" && g.viewpoint != "operator")
      check.error(cell["viewpoint"], "cell.viewpoint: expected robot or operator");
  }
  if (cell["camera"]) read_camera(check, cell["camera"], base, g.camera);
  if (const auto table = cell["table"]; table && !table.IsMap()) {
    check.error(table, "cell.table: expected a map {min: [x, y, z], max: [x, y, z]}");
  } else if (table) {
    check.keys(table, {"min", "max"}, "cell.table");
    if (table["min"]) g.table_min = check.vec3(table["min"], "cell.table.min").value_or(g.table_min);
    if (table["max"]) g.table_max = check.vec3(table["max"], "cell.table.max").value_or(g.table_max);
  }
  if (const auto slots = cell["slots"]) {
    if (!slots.IsMap()) check.error(slots, "cell.slots: expected a map of location: [x, y, z]");
    static const std::set<std::string> words = {"left", "right", "back", "front"};
    for (const auto& kv : slots) {
      const std::string where = kv.first.Scalar();
      if (!words.count(where)) {
        check.error(kv.first, "cell.slots: unknown location '" + where + "' (left, right, back, front)");
        continue;
      }
      if (auto p = check.vec3(kv.second, "cell.slots." + where)) g.slots.push_back({where, *p});
    }
  }
  if (cell["arm"]) {
    if (auto arm = check.string(cell["arm"], "cell.arm")) {
      g.arm_description = resolve(base, *arm).string();
      std::error_code ec;
      if (!fs::exists(g.arm_description, ec))
        check.error(cell["arm"], "cell.arm: file " + g.arm_description + " does not exist");
    }
  }
  if (cell["home"]) g.home = check.vec3(cell["home"], "cell.home").value_or(g.home);
  if (cell["safe_height"])
    g.safe_height = check.number(cell["safe_height"], "cell.safe_height").value_or(g.safe_height);
  if (cell["limits"]) {  // safe motion (core/program/safety.hpp)
    if (auto limits = program::read_motion_limits(cell["limits"], check.file()); !limits)
      check.add_text(limits.message());
  }
  if (cell["world"]) {
    if (auto w = check.string(cell["world"], "cell.world")) {
      out.world = resolve(base, *w);
      std::error_code ec;
      if (!fs::exists(out.world, ec))
        check.error(cell["world"], "cell.world: file " + out.world.string() + " does not exist");
    }
  }
}

void read_plugins(Checker& check, const YAML::Node& plugins, const fs::path& base, CellConfig& out) {
  if (!plugins.IsMap()) {
    check.error(plugins, "'plugins' must be a map of role: {plugin: NAME, params: {...}}");
    return;
  }
  std::set<std::string> role_keys;
  for (const auto& r : roles()) role_keys.insert(r.key);
  check.keys(plugins, role_keys, "plugins");
  for (const auto& kv : plugins) {
    const std::string role = kv.first.Scalar();
    if (!role_keys.count(role)) continue;
    const YAML::Node entry = kv.second;
    PluginChoice choice;
    choice.role = role;
    choice.line = entry.Mark().line + 1;
    choice.column = entry.Mark().column + 1;
    if (entry.IsScalar()) {
      choice.plugin = entry.Scalar();
    } else if (entry.IsMap()) {
      check.keys(entry, {"plugin", "library", "params"}, "plugins." + role);
      if (!entry["plugin"]) {
        check.error(entry, "plugins." + role + ": missing key 'plugin' (the plugin's name)");
        continue;
      }
      choice.plugin = check.string(entry["plugin"], "plugins." + role + ".plugin").value_or("");
      if (entry["library"])
        choice.library = resolve(base, check.string(entry["library"], "library").value_or(""));
      if (entry["params"]) choice.params.reset(entry["params"]);
    } else {
      check.error(entry, "plugins." + role + ": expected a plugin name or {plugin: NAME, params: {...}}");
      continue;
    }
    out.plugins[role] = choice;
  }
}

// The place of the first byte that text never holds (a control character other
// than tab, newline and carriage return), if any.
std::optional<YAML::Mark> first_control_byte(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  YAML::Mark mark;
  mark.line = mark.column = 0;
  for (char c; in.get(c);) {
    const auto b = static_cast<unsigned char>(c);
    if ((b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7f) return mark;
    if (b == '\n') {
      ++mark.line;
      mark.column = 0;
    } else {
      ++mark.column;
    }
  }
  return std::nullopt;
}

void check_plugins(Checker& check, const CellConfig& config) {
  const auto policy = default_search_policy(config.allow_untrusted_plugins);
  // Named references, not a structured binding: clang before 16 cannot capture one in a lambda.
  for (const auto& entry : config.plugins) {
    const std::string& role = entry.first;
    const PluginChoice& choice = entry.second;
    const YAML::Mark mark = [&] {
      YAML::Mark m;
      m.line = choice.line - 1;
      m.column = choice.column - 1;
      return m;
    }();
    auto lib = find_plugin(choice.plugin, choice.library, policy);
    if (!lib) {
      check.error(mark, "plugins." + role + ": " + lib.message());
      continue;
    }
    const auto& info = (*lib)->info();
    const auto expected = std::find_if(roles().begin(), roles().end(),
                                       [&](const Role& r) { return r.key == role; });
    if (info.interface_id != expected->interface_id) {
      check.error(mark, "plugins." + role + ": plugin '" + choice.plugin + "' implements " +
                            info.interface_id + ", but this role needs " + expected->interface_id);
      continue;
    }
    auto params = validate_params(choice.params, info.parameters, check.file(), choice.plugin,
                                  config.file.parent_path());
    check.add(params.problems);
  }
}

}  // namespace

Result<CellConfig> load_cell_config(const fs::path& file, bool with_plugins) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return make_error(file.string() + ": error: config file does not exist");
  CellConfig out;
  out.file = fs::absolute(file).lexically_normal();
  const fs::path base = out.file.parent_path();
  Checker check(file.string());
  if (auto binary = first_control_byte(file)) {  // YAML's own message would quote the raw byte
    check.error(*binary, "the file holds binary data, not YAML text");
    return check.as_error();
  }
  try {
    out.root = YAML::LoadFile(file.string());
  } catch (const YAML::ParserException& e) {
    check.error(e.mark, "YAML syntax: " + e.msg);
    return check.as_error();
  } catch (const YAML::Exception& e) {
    return make_error(file.string() + ": error: cannot read: " + e.what());
  }
  const YAML::Node& root = out.root;
  if (!root.IsMap()) {
    check.error(root, "a cell config is a map with the keys version, cell, plugins");
    return check.as_error();
  }
  check.keys(root, {"version", "cell", "plugins", "state_dir", "cache_dir", "allow_untrusted_plugins", "session"},
             "the config");
  if (root["version"]) {
    auto v = check.number(root["version"], "version");
    if (v && *v != 1) check.error(root["version"], "version: this sortcell reads config version 1");
  }
  if (root["allow_untrusted_plugins"]) {
    try {
      out.allow_untrusted_plugins = root["allow_untrusted_plugins"].as<bool>();
    } catch (const YAML::Exception&) {
      check.error(root["allow_untrusted_plugins"], "allow_untrusted_plugins: expected true or false");
    }
  }
  // yaml-cpp throws on a subscript of a scalar; whatever shape slips past the checks
  // becomes a diagnostic at its node, never an escaped exception.
  try {
    if (root["cell"]) read_cell(check, root["cell"], base, out);
    if (root["plugins"]) read_plugins(check, root["plugins"], base, out);
    else check.error(root, "missing key 'plugins' (which plugin serves each role)");
  } catch (const YAML::Exception& e) {
    check.error(e.mark, "unexpected structure: " + e.msg);
  }

  const std::string stem = out.file.stem().string();
  out.state_dir = root["state_dir"] && root["state_dir"].IsScalar()
                      ? resolve(base, root["state_dir"].Scalar())
                      : xdg_dir("XDG_STATE_HOME", ".local/state") / stem;
  out.cache_dir = root["cache_dir"] && root["cache_dir"].IsScalar()
                      ? resolve(base, root["cache_dir"].Scalar())
                      : xdg_dir("XDG_CACHE_HOME", ".cache");
  if (check.ok() && with_plugins) check_plugins(check, out);
  if (!check.ok()) return check.as_error();
  return out;
}

}  // namespace sortcell::kernel
