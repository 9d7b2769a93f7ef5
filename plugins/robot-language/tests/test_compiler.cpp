// Compiler and emitter on the default arm: the paper's program, passing points,
// straight lines, limits, unreachable targets.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include "compiler.hpp"
#include "emitter.hpp"
#include "sortcell/kinematics/arm.hpp"
#include "sortcell/program/safety.hpp"

using namespace sortcell;
using namespace sortcell::robot_language;

namespace {

// The row count docs/robot-language.md states for examples/programs/pick_place.rl.
constexpr std::size_t kPaperProgramRows = 132;

const Kinematics& arm() {
  static auto loaded = kinematics::load_arm(SORTCELL_SOURCE_DIR "/configs/arm/sortcell_arm.urdf",
                                            "base_link", "tool0");
  REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? "" : loaded.message()));
  return **loaded;
}

CompileOptions options() {
  CompileOptions o;
  for (double deg : {0.0, 20.0, 90.0, 0.0, 70.0, 0.0}) o.home_seed.push_back(deg * M_PI / 180);
  return o;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Checks what every compiled program must satisfy: passing points reached,
// lines straight, joint speeds within limits.
void check_matrix(const ParsedProgram& parsed, const ExecutionMatrix& m,
                  const program::MotionLimits& safety = {}) {
  const auto limits = arm().joints();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<double> previous;
  std::size_t r = 0;
  for (const auto& ins : parsed.instructions) {
    std::vector<const MatrixRow*> rows;
    while (r < m.rows.size() && m.rows[r].source_line == ins.line) rows.push_back(&m.rows[r++]);
    REQUIRE_MESSAGE(!rows.empty(), "no row for line " << ins.line);
    const bool move = ins.kind == Instruction::Kind::MoveP || ins.kind == Instruction::Kind::MoveL;
    for (const MatrixRow* row : rows) {
      if (row->check_code != kCheckMove && row->check_code != kCheckInit) continue;
      REQUIRE(row->joints.size() == limits.size());
      if (!previous.empty() && row->check_code == kCheckMove) {
        for (std::size_t i = 0; i < limits.size(); ++i) {
          CHECK(row->joints[i] >= limits[i].lower);
          CHECK(row->joints[i] <= limits[i].upper);
          if (row->duration > 0) {
            CHECK(std::abs(row->joints[i] - previous[i]) / row->duration <=
                  limits[i].velocity * (1 + 1e-6));
          }
        }
      }
      if (ins.kind == Instruction::Kind::MoveL) {
        const Eigen::Vector3d p = arm().forward(row->joints).translation();
        CHECK(distance_to_segment(p, position, ins.point) < 0.001);
      }
      previous = row->joints;
    }
    if (move) {
      const Eigen::Isometry3d reached = arm().forward(rows.back()->joints);
      CHECK((reached.translation() - ins.point).norm() < 0.0005);
      CHECK(reached.linear().col(2).z() == doctest::Approx(-1.0).epsilon(1e-4));
    }
    if (!previous.empty()) position = arm().forward(previous).translation();
  }
  CHECK(r == m.rows.size());
  // Safe motion with the default cell's limits: joint accelerations of the blended
  // rows too, the table, the baskets and the workspace.
  CellGeometry cell;
  cell.slots = {{"left", {0.35, 0.65, 0.0}},
                {"right", {0.35, -0.65, 0.0}},
                {"back", {-0.45, 0.0, 0.0}},
                {"front", {0.95, 0.0, 0.0}}};
  const auto refused = program::check_motion(m, arm(), cell, safety);
  CHECK_MESSAGE(refused.empty(), (refused.empty() ? "" : refused.front().message));
}

}  // namespace

TEST_CASE("the paper's pick-and-place program compiles to the documented rows") {
  const std::string file = SORTCELL_SOURCE_DIR "/examples/programs/pick_place.rl";
  const std::string source = read(file);
  REQUIRE(!source.empty());
  auto m = compile_source(source, file, &arm(), options());
  REQUIRE_MESSAGE(m.ok(), (m.ok() ? "" : m.message()));
  MESSAGE("pick_place.rl: " << m->rows.size() << " rows");
  CHECK(m->rows.size() == kPaperProgramRows);
  CHECK(m->rows.front().check_code == kCheckInit);
  CHECK(m->rows[1].check_code == kCheckBegin);
  CHECK(m->rows.back().check_code == kCheckEnd);
  int hands = 0, timers = 0;
  for (const auto& row : m->rows) {
    hands += row.check_code == kCheckHand;
    timers += row.check_code == kCheckTimer;
  }
  CHECK(hands == 3);
  CHECK(timers == 2);
  check_matrix(parse_program(source, file), *m);
}

TEST_CASE("MOVEL rows stay on the line, MOVEP and MOVEJ rows follow a trapezoid") {
  const std::string source =
      "INIT\nBEGIN\nMOVEP X 0.35 Y -0.30 Z 0.10\nMOVEL X 0.80 Y 0.35 Z 0.25 YAW 30 V 0.5\n"
      "MOVEL X 0.80 Y 0.35 Z 0.05\nMOVEJ 10 30 80 0 70 0 V 100\nMOVEP X -0.45 Y 0 Z 0.15\nEND\n";
  auto m = compile_source(source, "t.rl", &arm(), options());
  REQUIRE_MESSAGE(m.ok(), (m.ok() ? "" : m.message()));
  // The last MOVEP swings the arm over its top to the back slot, 1.6 m up:
  // above the default workspace (1.1 m), so it needs a taller one.
  program::MotionLimits tall;
  tall.workspace_min = Eigen::Vector3d(-1.5, -1.5, 0.0);
  tall.workspace_max = Eigen::Vector3d(1.5, 1.5, 2.0);
  check_matrix(parse_program(source, "t.rl"), *m, tall);
  CellGeometry cell;
  const auto refused = program::check_motion(*m, arm(), cell, {});
  REQUIRE_FALSE(refused.empty());
  CHECK(refused.front().message.find("(line 7, MOVEP X -0.45 Y 0 Z 0.15): the tool at (") !=
        std::string::npos);
  CHECK(refused.front().message.find("leaves the workspace") != std::string::npos);

  // The MOVEJ rows: speed rises, then falls (a trapezoid, not a jump).
  std::vector<double> speeds;
  const MatrixRow* last = nullptr;
  for (const auto& row : m->rows) {
    if (row.source_line == 6 && last) {
      double d = 0;
      for (std::size_t i = 0; i < row.joints.size(); ++i)
        d = std::max(d, std::abs(row.joints[i] - last->joints[i]));
      speeds.push_back(d / row.duration);
    }
    last = &row;
  }
  REQUIRE(speeds.size() >= 4);
  CHECK(speeds.front() < speeds[speeds.size() / 2]);
  CHECK(speeds.back() < speeds[speeds.size() / 2]);
}

TEST_CASE("unreachable targets are refused with their coordinates and position") {
  auto m = compile_source("INIT\nBEGIN\nMOVEP X 1.6 Y 0.6 Z 0.1\nMOVEL X 0.5 Y 0 Z -0.9\nEND\n",
                          "t.rl", &arm(), options());
  REQUIRE_FALSE(m.ok());
  CHECK(m.message().find("t.rl:3:7: error: MOVEP: (1.600, 0.600, 0.100) is out of reach") !=
        std::string::npos);
  CHECK(m.message().find("t.rl:4:7: error: MOVEL") != std::string::npos);
  CHECK(m.message().find("(0.500, 0.000, -0.900)") != std::string::npos);

  auto j = compile_source("INIT\nBEGIN\nMOVEJ 0 150 0 0 0 0\nEND\n", "t.rl", &arm(), options());
  REQUIRE_FALSE(j.ok());
  CHECK(j.message().find(
            "t.rl:3:7: error: MOVEJ: joint 2 (joint_2) at 150.0 degrees is beyond its limits") !=
        std::string::npos);
}

TEST_CASE("no arm, row cap") {
  auto none = compile_source("INIT\nBEGIN\nHAND ON\nMOVEP X 0.5 Y 0 Z 0.2\nEND\n", "t.rl", nullptr,
                             options());
  REQUIRE_FALSE(none.ok());
  CHECK(none.message().find("t.rl:4:1: error: this cell has no arm") != std::string::npos);
  auto hands = compile_source("INIT\nBEGIN\nHAND ON\nTIMER 1\nEND\n", "t.rl", nullptr, options());
  REQUIRE(hands.ok());
  CHECK(hands->rows.size() == 5);

  CompileOptions small = options();
  small.max_rows = 20;
  auto capped =
      compile_source("INIT\nBEGIN\nMOVEP X 0.8 Y 0.4 Z 0.1\nMOVEP X 0.3 Y -0.4 Z 0.1\nEND\n",
                     "t.rl", &arm(), small);
  REQUIRE_FALSE(capped.ok());
  CHECK(capped.message().find("would exceed 20 rows") != std::string::npos);
}

TEST_CASE("an emitted program for two tasks compiles and reaches every passing point") {
  Intention in;
  in.home = {0.3, 0.0, 0.6};
  in.safe_height = 0.30;
  in.speed = 0.2;
  PickPlaceTask apple;
  apple.object_id = 3, apple.label = "red apple", apple.destination = "left basket";
  apple.grasp = {0.45, -0.10, 0.04};
  apple.approach = apple.grasp + Eigen::Vector3d(0, 0, 0.1);
  apple.place = {0.35, 0.65, 0.20};
  apple.place_above = apple.place + Eigen::Vector3d(0, 0, 0.1);
  PickPlaceTask banana = apple;
  banana.object_id = 5, banana.label = "banana\nwith a line break",
  banana.destination = "right basket";
  banana.grasp = {0.70, 0.30, 0.02};
  banana.approach = banana.grasp + Eigen::Vector3d(0, 0, 0.1);
  banana.yaw = 0.6;
  banana.place = {0.35, -0.65, 0.20};
  banana.place_above = banana.place + Eigen::Vector3d(0, 0, 0.1);
  in.tasks = {apple, banana};

  const std::string source = emit_program(in);
  INFO(source);
  CHECK(source.find("# task 1: red apple (object 3) -> left basket") != std::string::npos);
  CHECK(source.find("banana with a line break") != std::string::npos);
  const auto parsed = parse_program(source, "emitted.rl");
  REQUIRE_MESSAGE(parsed.diagnostics.empty(), parsed.diagnostics.front().format());
  auto m = compile_program(parsed.instructions, &arm(), options(), "emitted.rl");
  REQUIRE_MESSAGE(m.ok(), (m.ok() ? "" : m.message()));
  check_matrix(parsed, *m);
  // The banana's grasp row turns the gripper by its yaw.
  bool turned = false;
  for (const auto& ins : parsed.instructions) {
    if (ins.kind == Instruction::Kind::MoveL && ins.point.isApprox(banana.grasp)) {
      turned = std::abs(ins.yaw - 0.6) < 1e-3;
    }
  }
  CHECK(turned);
}
