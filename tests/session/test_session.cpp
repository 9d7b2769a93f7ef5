// The paper's dialogue and its three demonstration scenes, closed loop: the
// synthetic camera renders the simulated world, the default recogniser builds
// the map, the simulated arm sorts, on one state folder.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/session.hpp"

using namespace sortcell;
using namespace sortcell::kernel;
using sortcell::conformance::TempDir;

namespace {

const std::filesystem::path kSource = SORTCELL_SOURCE_DIR;

SessionReport run_session(const SessionSetup& options, const std::string& language = "auto") {
  auto cell = open_session_cell(options);
  REQUIRE_MESSAGE(cell.ok(), (cell.ok() ? "" : cell.message()));
  SessionOptions session_options;
  session_options.language = language;
  Session session(**cell, session_options);
  auto report = session.run();
  REQUIRE_MESSAGE(report.ok(), (report.ok() ? "" : report.message()));
  return *report;
}

// A bundled world and script (paths in the source tree) on the default cell.
SessionReport run_scene(const std::filesystem::path& state, const std::string& world,
                        const std::string& script, const std::string& language = "auto") {
  return run_session({.config = kSource / "configs/fruit_cell.yaml",
                      .state_dir = state,
                      .script = kSource / script,
                      .world = kSource / world},
                     language);
}

// User turns written to DIR/turns.txt, on the default cell and the paper's world.
SessionReport run_turns(const std::filesystem::path& dir, const std::string& turns) {
  const auto script = dir / "turns.txt";
  std::ofstream(script) << turns;
  return run_session({.config = kSource / "configs/fruit_cell.yaml",
                      .state_dir = dir / "state",
                      .script = script,
                      .world = kSource / "configs/worlds/paper.yaml"});
}

std::vector<std::string> robot_lines(const SessionReport& r) {
  std::vector<std::string> out;
  for (const auto& t : r.transcript)
    if (t.speaker == "robot") out.push_back(t.text);
  return out;
}

// "apple/red" -> where each ended up, counted.
std::map<std::string, std::map<std::string, int>> placement(const SessionReport& r) {
  std::map<std::string, std::map<std::string, int>> out;
  for (const auto& o : r.objects)
    ++out[o.name + (o.colour.empty() ? "" : "/" + o.colour)][o.final_place];
  return out;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace

TEST_CASE("the paper's dialogue sorts three red apples left and two green apples right") {
  TempDir state{"sortcell-session"};
  auto report = run_scene(state.path, "configs/worlds/paper.yaml",
                          "examples/fruit_sorting/paper_dialogue.txt");
  const auto lines = robot_lines(report);
  INFO(report.to_json());
  REQUIRE(lines.size() == 6);
  CHECK(lines[0] == "Hi, I am WUSTER, what can I do for you?");
  CHECK(starts_with(lines[1], "Here are "));  // the scene in words
  CHECK(lines[1].find("three red apples") != std::string::npos);
  CHECK(lines[1].find("two green apples") != std::string::npos);
  CHECK(lines[2] == "Okay.");
  CHECK(starts_with(lines[3], "Here are still two green apples"));
  CHECK(lines[4] == "Okay.");
  CHECK(lines[5] == "Sorting is completed.");
  const auto where = placement(report);
  CHECK(where.at("apple/red").at("left") == 3);
  CHECK(where.at("apple/green").at("right") == 2);
  CHECK(report.picks == 5);
  CHECK(report.completed);
  CHECK(report.faults.empty());
  CHECK(report.rules_json.size() == 2);
}

TEST_CASE("the paper's dialogue in Chinese") {
  TempDir state{"sortcell-session"};
  auto report = run_scene(state.path, "configs/worlds/paper.yaml",
                          "examples/fruit_sorting/paper_dialogue_zh.txt");
  INFO(report.to_json());
  const auto where = placement(report);
  CHECK(where.at("apple/red").at("left") == 3);
  CHECK(where.at("apple/green").at("right") == 2);
  const auto lines = robot_lines(report);
  REQUIRE_FALSE(lines.empty());
  CHECK(lines.back() == "分拣完成。");
}

TEST_CASE("the three demonstration scenes, one rule base") {
  TempDir state{"sortcell-session"};
  auto s1 = run_scene(state.path, "examples/fruit_sorting/scene1_world.yaml",
                      "examples/fruit_sorting/scene1_script.txt");
  INFO(s1.to_json());
  CHECK(placement(s1).at("apple/red").at("left") == 3);
  CHECK(placement(s1).at("apple/green").at("right") == 2);

  auto s2 = run_scene(state.path, "examples/fruit_sorting/scene2_world.yaml",
                      "examples/fruit_sorting/scene2_script.txt");
  INFO(s2.to_json());
  const auto l2 = robot_lines(s2);
  // Apples first, by the old rules, without asking; then one question about the bananas.
  REQUIRE(l2.size() == 4);
  CHECK(starts_with(l2[1], "Here are still two"));
  CHECK(l2[1].find("bananas") != std::string::npos);
  CHECK(l2[2] == "Okay.");
  CHECK(l2[3] == "Sorting is completed.");
  CHECK(placement(s2).at("banana/yellow").at("right") == 2);
  CHECK(placement(s2).at("apple/red").at("left") == 2);

  auto s3 = run_scene(state.path, "examples/fruit_sorting/scene3_world.yaml",
                      "examples/fruit_sorting/scene3_script.txt");
  INFO(s3.to_json());
  const auto l3 = robot_lines(s3);
  REQUIRE(l3.size() == 2);  // greeting, completed: nothing asked
  CHECK(l3[1] == "Sorting is completed.");
  CHECK(placement(s3).at("apple/green").at("right") == 2);
  CHECK(placement(s3).at("banana/yellow").at("right") == 1);
  CHECK(s3.rules_json.size() == 3);
}

TEST_CASE("one turn with two commands makes two rules") {
  TempDir state{"sortcell-session"};
  const auto report = run_turns(state.path,
                                "Put the apples that are red in the left basket and the green ones "
                                "in the right basket.\n");
  INFO(report.to_json());
  const auto lines = robot_lines(report);
  REQUIRE(lines.size() == 4);
  CHECK(lines[1] == "Okay.");
  CHECK(lines[2] == "Okay.");
  CHECK(lines[3] == "Sorting is completed.");
  CHECK(placement(report).at("apple/red").at("left") == 3);
  CHECK(placement(report).at("apple/green").at("right") == 2);
  CHECK(report.rules_json.size() == 2);
}

TEST_CASE("a command that excludes objects is answered with why, and makes no rule") {
  TempDir state{"sortcell-session"};
  const auto report = run_turns(state.path,
                                "Put the apples that are not red in the left basket.\n"
                                "Place all red apples in the left basket.\n"
                                "Put all green apples in the right basket.\n");
  INFO(report.to_json());
  const auto lines = robot_lines(report);
  REQUIRE(lines.size() >= 2);
  CHECK(starts_with(lines[1], "I can only sort the objects you name"));
  CHECK(placement(report).at("apple/red").at("left") == 3);
  CHECK(placement(report).at("apple/green").at("right") == 2);
  CHECK(report.rules_json.size() == 2);
}

TEST_CASE(
    "an object not on the table gets guidance naming what is there, and the session goes on") {
  TempDir state{"sortcell-session"};
  auto report = run_scene(state.path, "configs/worlds/paper.yaml",
                          "examples/fruit_sorting/invalid_rules.txt");
  INFO(report.to_json());
  const auto lines = robot_lines(report);
  REQUIRE(lines.size() >= 3);
  CHECK(lines[1].find("apple") != std::string::npos);  // names what is there
  CHECK(placement(report).at("apple/red").at("left") == 3);
}

TEST_CASE(
    "a destination out of reach is explained in words, nothing moves there, and the session goes "
    "on") {
  TempDir state{"sortcell-session"};
  // The default cell with its back slot moved far beyond the arm's reach.
  YAML::Node cfg = YAML::LoadFile((kSource / "configs/fruit_cell.yaml").string());
  const auto configs = kSource / "configs";
  for (const char* key : {"camera", "arm", "world"})
    cfg["cell"][key] = (configs / cfg["cell"][key].as<std::string>()).string();
  cfg["cell"]["slots"]["back"] = std::vector<double>{-1.60, 0.60, 0.0};
  cfg["plugins"]["recogniser"]["params"]["models"] = (configs / "models/fruit").string();
  const auto config = state.path / "far_cell.yaml";
  std::ofstream(config) << cfg;
  const auto world = state.path / "world.yaml";
  std::ofstream(world)
      << "seed: 1\nobjects: [{name: apple, colour: red, count: 2}]\n"
         "destinations: [{name: basket, location: left}, {name: box, location: back}]\n";
  const auto script = state.path / "turns.txt";
  std::ofstream(script)
      << "Put all red apples in the back box.\nPlace all red apples in the left basket.\n";

  const auto report = run_session(
      {.config = config, .state_dir = state.path / "state", .script = script, .world = world});
  INFO(report.to_json());
  const auto lines = robot_lines(report);
  const bool explained = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("back box") != std::string::npos && l.find("out of reach") != std::string::npos;
  });
  CHECK(explained);
  CHECK(placement(report).at("apple/red").at("left") == 2);
  CHECK(report.completed);
}

TEST_CASE("a fruit inside the front destination's box is explained and left; the others sort") {
  TempDir state{"sortcell-session"};
  // The default cell's front slot box (0.30 m around (0.95, 0, 0)) reaches over the table's
  // front edge: an apple lying there cannot be picked without entering its walls.
  const auto world = state.path / "world.yaml";
  std::ofstream(world) << "seed: 2\nobjects:\n"
                          "  - {name: apple, colour: red, pose: {x: 0.80, y: 0.09}}\n"
                          "  - {name: apple, colour: red, pose: {x: 0.50, y: -0.10}}\n"
                          "destinations: [{name: basket, location: left}]\n";
  const auto script = state.path / "turns.txt";
  std::ofstream(script) << "Put all red apples in the left basket.\n";
  const auto report = run_session({.config = kSource / "configs/fruit_cell.yaml",
                                   .state_dir = state.path / "state",
                                   .script = script,
                                   .world = world});
  INFO(report.to_json());
  const auto lines = robot_lines(report);
  const bool explained = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("of the front destination's walls") != std::string::npos;
  });
  CHECK(explained);
  CHECK(placement(report).at("apple/red").at("left") == 1);
  CHECK(placement(report).at("apple/red").at("table") == 1);
  CHECK(report.faults.empty());
  CHECK(report.picks == 1);
}
