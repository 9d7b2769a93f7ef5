#include <doctest/doctest.h>

#include <cstdlib>
#include <regex>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/scene_source.hpp"
#include "test_support.hpp"

using namespace sortcell;
using namespace sortcell::kernel;
using sortcell::test::contains;

namespace {
// The fakes are found through SORTCELL_PLUGIN_PATH, as a user's plugins would be.
struct PluginPath {
  PluginPath() { ::setenv("SORTCELL_PLUGIN_PATH", SORTCELL_FAKE_PLUGIN_DIR, 1); }
};
const PluginPath plugin_path;

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')) + 1; }
}  // namespace

TEST_CASE("a valid config loads with its geometry and plugins") {
  sortcell::test::Scratch dir;
  auto file = dir.write("cell.yaml", R"(version: 1
cell:
  name: TESTER
  viewpoint: operator
  table: {min: [0.2, -0.4, 0.0], max: [0.8, 0.4, 0.0]}
  slots: {left: [0.35, 0.65, 0.0], right: [0.35, -0.65, 0.0]}
  home: [0.3, 0.0, 0.5]
  safe_height: 0.25
state_dir: state
plugins:
  scene_source: {plugin: fake_scene_source, params: {width: 8}}
  joint_bus: fake_joint_bus
  speech: {plugin: fake_speech}
)");
  auto cfg = load_cell_config(file);
  REQUIRE_MESSAGE(cfg.ok(), (cfg.ok() ? "" : cfg.message()));
  CHECK(cfg->geometry.robot_name == "TESTER");
  CHECK(cfg->plugins.at("speech").params.IsNull());  // no params: the declared defaults
  CHECK(cfg->geometry.viewpoint == "operator");
  CHECK(cfg->geometry.slots.size() == 2);
  CHECK(cfg->geometry.safe_height == doctest::Approx(0.25));
  CHECK(cfg->state_dir == dir.path() / "state");  // relative to the config file
  CHECK(cfg->plugins.at("scene_source").plugin == "fake_scene_source");

  auto cell = Cell::open(*cfg);
  REQUIRE(cell.ok());
  auto source = (*cell)->get<SceneSource>("scene_source");
  REQUIRE_MESSAGE(source.ok(), (source.ok() ? "" : source.message()));
  auto frame = (*source)->grab();
  REQUIRE(frame.ok());
  CHECK(frame->cloud->width == 8);
  CHECK((*cell)->get<SceneSource>("scene_source")->get() == source->get());  // one instance per role
}

TEST_CASE("every problem of a config is reported at once, each with FILE:LINE:COL") {
  sortcell::test::Scratch dir;
  auto file = dir.write("bad.yaml", R"(version: 1
colour: red
cell:
  viewpoint: sideways
  slots: {left: [0.35, 0.65], middle: [0, 0, 0]}
plugins:
  scene_source: {plugin: fake_scene_source, params: {width: 9999, height: wide, depth: 3}}
  recogniser: {params: {}}
  teleporter: fake_joint_bus
)");
  auto cfg = load_cell_config(file);
  REQUIRE_FALSE(cfg.ok());
  const std::string& m = cfg.message();
  INFO(m);
  CHECK(contains(m, file.string() + ":2:1: error: unknown key 'colour' in the config"));
  CHECK(contains(m, file.string() + ":4:14: error: cell.viewpoint: expected robot or operator"));
  CHECK(contains(m, "cell.slots.left: expected a list of 3 numbers"));
  CHECK(contains(m, "unknown location 'middle'"));
  CHECK(contains(m, "missing key 'plugin'"));
  CHECK(contains(m, ":9:3: error: unknown key 'teleporter' in plugins"));
  // Parameter problems only appear once the structure is right; they are tested below.
  const std::regex located("^.+:[0-9]+:[0-9]+: error: .+$");
  std::istringstream lines(m);
  for (std::string line; std::getline(lines, line);) CHECK_MESSAGE(std::regex_match(line, located), line);
  CHECK(count_lines(m) >= 6);
}

TEST_CASE("plugin parameters are validated against the declaration, all problems at once") {
  sortcell::test::Scratch dir;
  auto file = dir.write("params.yaml", R"(plugins:
  scene_source:
    plugin: fake_scene_source
    params:
      width: 9999
      height: wide
      depth: 3
)");
  auto cfg = load_cell_config(file);
  REQUIRE_FALSE(cfg.ok());
  const std::string& m = cfg.message();
  INFO(m);
  CHECK(contains(m, ":5:14: error: plugin 'fake_scene_source': parameter 'width': value 9999 out of range"));
  CHECK(contains(m, ":6:15: error: plugin 'fake_scene_source': parameter 'height': expected int"));
  CHECK(contains(m, ":7:7: error: plugin 'fake_scene_source': unknown parameter 'depth'"));
  CHECK(count_lines(m) == 3);
}

TEST_CASE("config failures name what is wrong") {
  sortcell::test::Scratch dir;
  SUBCASE("YAML syntax") {
    auto file = dir.write("syntax.yaml", "plugins:\n  scene_source: {plugin: [unclosed\n");
    auto cfg = load_cell_config(file);
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), file.string() + ":"));
    CHECK(contains(cfg.message(), "error: YAML syntax"));
  }
  SUBCASE("a plugin that does not exist") {
    auto file = dir.write("missing.yaml", "plugins:\n  recogniser: no_such_recogniser\n");
    auto cfg = load_cell_config(file);
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), ":2:15: error: plugins.recogniser: plugin 'no_such_recogniser' not found"));
    CHECK(contains(cfg.message(), "available plugins:"));
  }
  SUBCASE("a plugin in the wrong role") {
    auto file = dir.write("role.yaml", "plugins:\n  joint_bus: fake_recogniser\n");
    auto cfg = load_cell_config(file);
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), "plugin 'fake_recogniser' implements sortcell.Recogniser, but this role needs sortcell.JointBus"));
  }
  SUBCASE("a missing required key") {
    auto file = dir.write("noplugins.yaml", "version: 1\n");
    auto cfg = load_cell_config(file);
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), "missing key 'plugins'"));
  }
  SUBCASE("a file that does not exist") {
    auto cfg = load_cell_config(dir.path() / "nope.yaml");
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), "nope.yaml: error: config file does not exist"));
  }
  SUBCASE("a future config version") {
    auto file = dir.write("future.yaml", "version: 7\nplugins: {}\n");
    auto cfg = load_cell_config(file);
    REQUIRE_FALSE(cfg.ok());
    CHECK(contains(cfg.message(), ":1:10: error: version: this sortcell reads config version 1"));
  }
}

TEST_CASE("a plugin that fails to configure is reported with its role and nothing starts") {
  sortcell::test::Scratch dir;
  auto file = dir.write("fail.yaml",
                        "state_dir: state\nplugins:\n  scene_source: {plugin: fake_scene_source, params: {fail_on: [configure]}}\n");
  auto cfg = load_cell_config(file);
  REQUIRE(cfg.ok());
  auto cell = Cell::open(*cfg);
  REQUIRE(cell.ok());
  auto source = (*cell)->get<SceneSource>("scene_source");
  REQUIRE_FALSE(source.ok());
  CHECK(contains(source.message(), ":3:17: error: plugins.scene_source: fake failure in configure"));
}
