// A session killed at any moment (kill -9, through the kernel's fault points)
// and restarted on the same state folder keeps every rule given before the
// kill and never places an object twice; a stop typed while the arm moves is
// heard, and a new round works after it.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/session.hpp"
#include "sortcell/scene/world.hpp"

using namespace sortcell;
using namespace sortcell::kernel;
using sortcell::conformance::TempDir;

namespace {

const std::filesystem::path kSource = SORTCELL_SOURCE_DIR;
const std::filesystem::path kConfig = kSource / "configs/fruit_cell.yaml";
const std::filesystem::path kDialogue = kSource / "examples/fruit_sorting/paper_dialogue.txt";

// Runs `sortcell run` with SORTCELL_FAULTS set (or unset when empty).
sortcell::testing::ChildExit run_cli(const std::vector<std::string>& args,
                                     const std::string& faults) {
  std::vector<std::string> argv{SORTCELL_CLI, "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::optional<std::string> fault_env;
  if (!faults.empty()) fault_env = faults;
  return sortcell::testing::run_child(argv, {{"SORTCELL_FAULTS", fault_env}}, {});
}

// What the saved world holds: object id -> where it is ("table", "held", or a slot word).
std::map<int, std::string> saved_world(const std::filesystem::path& state) {
  auto config = load_cell_config(kConfig);
  REQUIRE(config.ok());
  auto world = scene::SimWorld::open(state, config->geometry);
  REQUIRE_MESSAGE(world.ok(), (world.ok() ? "" : world.message()));
  std::map<int, std::string> out;
  for (const auto& o : (*world)->objects())
    out[o.id] = o.where == WorldObject::Where::Destination ? o.location
                : o.where == WorldObject::Where::Held      ? "held"
                                                           : "table";
  return out;
}

nlohmann::json read_report(const std::filesystem::path& file) {
  std::ifstream in(file);
  REQUIRE_MESSAGE(in.good(), file.string());
  return nlohmann::json::parse(in);
}

bool has_rule(const nlohmann::json& report, const std::string& colour,
              const std::string& location) {
  for (const auto& r : report["rules"])
    if (r.dump().find(colour) != std::string::npos && r.dump().find(location) != std::string::npos)
      return true;
  return false;
}

}  // namespace

TEST_CASE("killed at any fault point and restarted: rules kept, nothing placed twice") {
  // Where the paper's session can die: after the first rule, before the red
  // round moves, holding the second red apple, after the first release, and
  // holding the first green apple.
  const std::vector<std::string> points = {"session.after_rule=1", "session.before_execute=1",
                                           "session.after_grasp=2", "session.after_release=1",
                                           "session.after_grasp=4"};
  for (const auto& point : points) {
    CAPTURE(point);
    TempDir state{"sortcell-restart"};
    const auto report = state.path / "report.json";
    const auto killed = run_cli({"--config", kConfig.string(), "--script", kDialogue.string(),
                                 "--world", (kSource / "configs/worlds/paper.yaml").string(),
                                 "--state", state.path.string(), "--report", report.string()},
                                point);
    REQUIRE(killed.signal == SIGKILL);
    CHECK_FALSE(std::filesystem::exists(report));

    const auto before = saved_world(state.path);
    REQUIRE(before.size() == 5);
    int placed_before = 0;
    for (const auto& [id, where] : before) placed_before += (where == "left" || where == "right");

    // The user starts over with the same words, the same config and state folder.
    const auto restarted = run_cli({"--config", kConfig.string(), "--script", kDialogue.string(),
                                    "--state", state.path.string(), "--report", report.string()},
                                   "");
    REQUIRE(restarted.signal == 0);
    CHECK(restarted.exit_code == 0);
    const auto r = read_report(report);
    INFO(r.dump(2));
    CHECK(r["completed"] == true);
    CHECK(r["picks"] == 5 - placed_before);  // each object moved once in all
    std::map<std::string, int> final_places;
    for (const auto& o : r["objects"])
      ++final_places[o["colour"].get<std::string>() + "/" + o["final"].get<std::string>()];
    CHECK(final_places["red/left"] == 3);
    CHECK(final_places["green/right"] == 2);
    CHECK(has_rule(r, "green", "right"));
    CHECK(has_rule(r, "red", "left"));
    // Objects placed before the kill were not touched again.
    const auto after = saved_world(state.path);
    for (const auto& [id, where] : before)
      if (where == "left" || where == "right") CHECK(after.at(id) == where);
  }
}

TEST_CASE("a stop typed while the arm moves halts the round; a new round works after it") {
  TempDir dir{"sortcell-restart"};
  const auto script = dir.path / "stop.txt";
  std::ofstream(script) << "Place all red apples in the left basket.\nwhile moving: stop\n";
  const auto state = dir.path / "state";
  {
    auto cell = open_session_cell({.config = kConfig,
                                   .state_dir = state,
                                   .script = script,
                                   .world = kSource / "configs/worlds/paper.yaml"});
    REQUIRE(cell.ok());
    Session session(**cell, {});
    auto report = session.run();
    REQUIRE(report.ok());
    INFO(report->to_json());
    REQUIRE(report->transcript.size() >= 2);
    CHECK(report->transcript[report->transcript.size() - 2].text == "stop");
    CHECK(report->transcript.back().text == "Okay, I stop.");
    CHECK(report->picks < 3);  // the round did not finish
    CHECK(report->faults.empty());
  }
  // Restarted: the red rule stands, an object held at the stop is back on the table.
  const auto rest = dir.path / "rest.txt";
  std::ofstream(rest) << "Put all green apples in the right basket.\n";
  auto cell =
      open_session_cell({.config = kConfig, .state_dir = state, .script = rest, .world = {}});
  REQUIRE(cell.ok());
  Session session(**cell, {});
  auto report = session.run();
  REQUIRE(report.ok());
  INFO(report->to_json());
  CHECK(report->completed);
  std::map<std::string, int> places;
  for (const auto& o : report->objects) ++places[o.colour + "/" + o.final_place];
  CHECK(places["red/left"] == 3);
  CHECK(places["green/right"] == 2);
}
