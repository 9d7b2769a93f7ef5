// Safe motion: check_motion() refuses each kind of violation with its reason
// before anything runs, and a pick-and-place inside the limits passes.
#include <doctest/doctest.h>
#include <spdlog/sinks/null_sink.h>

#include "sortcell/kinematics/arm.hpp"
#include "sortcell/program/executor.hpp"
#include "sortcell/program/safety.hpp"

using namespace sortcell;
using program::check_motion;
using program::MotionLimits;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::unique_ptr<Kinematics> arm_with(const std::vector<double>& accelerations = {}) {
  auto loaded = kinematics::load_arm(SORTCELL_ARM_URDF, "base_link", "tool0", accelerations);
  REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? "" : loaded.message()));
  return std::move(*loaded);
}

CellGeometry default_cell() {
  CellGeometry cell;
  cell.slots = {{"left", {0.35, 0.65, 0.0}}, {"right", {0.35, -0.65, 0.0}}};
  return cell;
}

// Builds a matrix the way the compiler does: INIT at home, then straight lines
// (one program line each, 1 cm rows of `row_time` s) and HAND rows.
struct Program {
  const Kinematics& arm;
  ExecutionMatrix m;
  std::vector<double> q;
  Eigen::Vector3d at;
  int line = 1;
  double row_time = 0.5;

  explicit Program(const Kinematics& a, Eigen::Vector3d home = {0.3, 0.0, 0.6}) : arm(a), at(home) {
    auto h = arm.inverse(kinematics::tool_down(home), {0, 0.35, 1.57, 0, 1.22, 0});
    REQUIRE(h.ok());
    q = *h;
    MatrixRow init;
    init.check_code = kCheckInit, init.joints = q, init.source_line = line++, init.note = "INIT";
    m.rows.push_back(init);
  }
  Program& line_to(const Eigen::Vector3d& to) {
    const auto poses =
        kinematics::interpolate_line(kinematics::tool_down(at), kinematics::tool_down(to), 0.01);
    auto path = kinematics::solve_path(arm, poses, q);
    REQUIRE_MESSAGE(path.ok(), (path.ok() ? "" : path.message()));
    for (const auto& p : *path) {
      MatrixRow r;
      r.check_code = kCheckMove, r.joints = p, r.duration = row_time, r.source_line = line;
      r.note = "MOVEL";
      m.rows.push_back(r);
    }
    q = path->back(), at = to, ++line;
    return *this;
  }
  Program& hand(bool close) {
    m.rows.push_back(
        {kCheckHand, {}, 0.5, close ? 1.0 : 0.0, line++, close ? "HAND ON" : "HAND OFF"});
    return *this;
  }
};

std::vector<program::Violation> check(const Program& p, const MotionLimits& limits = {},
                                      const CellGeometry& cell = default_cell()) {
  return check_motion(p.m, p.arm, cell, limits);
}

}  // namespace

TEST_CASE("a pick-and-place inside the limits passes") {
  auto arm = arm_with();
  Program p(*arm);
  p.line_to({0.5, 0.1, 0.3}).line_to({0.5, 0.1, 0.12}).hand(false);
  p.line_to({0.5, 0.1, 0.015}).hand(true).line_to({0.5, 0.1, 0.3});
  p.line_to({0.35, 0.6, 0.3}).line_to({0.35, 0.6, 0.2}).hand(false).line_to({0.35, 0.6, 0.3});
  const auto v = check(p);
  CHECK_MESSAGE(v.empty(), (v.empty() ? "" : v.front().message));
}

TEST_CASE("a target outside the workspace box is refused with the box") {
  auto arm = arm_with();
  Program p(*arm);
  p.line_to({0.5, 0.0, 0.6});
  MotionLimits limits;
  limits.workspace_min = Eigen::Vector3d(0.0, -1.0, 0.0);
  limits.workspace_max = Eigen::Vector3d(1.0, 1.0, 0.5);
  const auto v = check(p, limits);
  REQUIRE_FALSE(v.empty());
  CHECK(v[0].row == 0);
  CHECK(v[0].message ==
        "row 1 (line 1, INIT): the tool at (0.300, 0.000, 0.600) leaves the workspace "
        "(0.000, -1.000, 0.000) to (1.000, 1.000, 0.500)");
  // Without a configured box: around the table, the slots and home.
  const auto [lo, hi] = program::workspace_of(default_cell(), {});
  CHECK(lo.x() == doctest::Approx(-0.05));
  CHECK(hi.y() == doctest::Approx(0.95));
  CHECK(lo.z() == doctest::Approx(0.0));
  CHECK(hi.z() == doctest::Approx(1.1));
}

TEST_CASE("joint limits, joint speeds and the tool speed are refused with the values") {
  auto arm = arm_with();
  {
    Program p(*arm);
    MatrixRow r = p.m.rows[0];
    r.check_code = kCheckMove, r.joints[5] = 3.5, r.duration = 2.0, r.source_line = 2,
    r.note = "MOVEJ";
    p.m.rows.push_back(r);
    const auto v = check(p);
    REQUIRE(v.size() == 1);
    CHECK(v[0].message ==
          "row 2 (line 2, MOVEJ): joint 6 (joint_6) at 200.5 degrees is beyond its limits "
          "(-185.1 to 185.1 degrees)");
  }
  {
    Program p(*arm);
    for (int k = 1; k <= 2; ++k) {
      MatrixRow r = p.m.rows[0];
      r.check_code = kCheckMove, r.joints[0] += 0.25 * k, r.duration = 0.1, r.source_line = 2;
      r.note = "MOVEJ";
      p.m.rows.push_back(r);
    }
    const auto v = check(p);
    REQUIRE_FALSE(v.empty());
    CHECK(v[0].message ==
          "row 2 (line 2, MOVEJ): joint 1 (joint_1) would turn at 2.50 rad/s, above its limit of "
          "1.50 rad/s");
  }
  {
    Program p(*arm);
    p.row_time = 0.1;  // 1 cm rows: 0.1 m/s
    p.line_to({0.3, 0.0, 0.5});
    MotionLimits slow;
    slow.tool_speed = 0.05;
    const auto v = check(p, slow);
    REQUIRE_FALSE(v.empty());
    CHECK(v[0].row == 1);
    CHECK(contains(v[0].message,
                   "the tool would move at 0.10 m/s, above the cell's limit of 0.05 m/s"));
  }
}

TEST_CASE("joint accelerations within one blended motion are capped by the config") {
  auto slow = arm_with({0.01, 0.01, 0.01, 0.01, 0.01, 0.01});
  Program p(*slow);
  p.line_to({0.3, 0.1, 0.6});
  const auto v = check(p);
  REQUIRE_FALSE(v.empty());
  CHECK(v[0].row == 1);
  CHECK(contains(v[0].message, "row 2 (line 2, MOVEL): joint "));
  CHECK(contains(v[0].message, "rad/s^2, above its limit of 0.01 rad/s^2"));
  auto normal = arm_with();
  Program q(*normal);
  q.line_to({0.3, 0.1, 0.6});
  CHECK(check(q).empty());
}

TEST_CASE("the table is never penetrated; low only at a grasp point") {
  auto arm = arm_with();
  {  // Down to 15 mm with the gripper closing there: allowed.
    Program p(*arm);
    p.line_to({0.5, 0.1, 0.2}).line_to({0.5, 0.1, 0.015}).hand(true).line_to({0.5, 0.1, 0.2});
    CHECK(check(p).empty());
  }
  {  // The same low point, but the gripper acts elsewhere: refused.
    Program p(*arm);
    p.hand(false).line_to({0.5, 0.1, 0.2}).line_to({0.5, 0.1, 0.015}).line_to({0.5, 0.1, 0.2});
    const auto v = check(p);
    REQUIRE_FALSE(v.empty());
    CHECK(contains(v[0].message, "(line 4, MOVEL): the tool at (0.500, 0.100, 0.0"));
    CHECK(contains(v[0].message,
                   "m above the table, lower than the 0.030 m allowed away from a "
                   "grasp point"));
  }
  {  // Sideways at grasp height, away from the grasp point: refused.
    Program p(*arm);
    p.line_to({0.5, 0.1, 0.2}).line_to({0.5, 0.1, 0.02}).hand(true).line_to({0.6, 0.1, 0.02});
    const auto v = check(p);
    REQUIRE_FALSE(v.empty());
    CHECK(contains(v[0].message, "lower than the 0.030 m allowed away from a grasp point"));
    CHECK(contains(v[0].message, "(line 5, MOVEL): the tool at (0.5"));
  }
  {  // Below the table top: refused even at a grasp point.
    Program p(*arm);
    p.line_to({0.5, 0.1, 0.2}).line_to({0.5, 0.1, -0.02}).hand(true);
    const auto v = check(p);
    REQUIRE_FALSE(v.empty());
    CHECK_MESSAGE(contains(v[0].message, "would go into the table (its top is at z = 0.000 m)"),
                  v[0].message);
  }
}

TEST_CASE("a destination is entered only from above its walls") {
  auto arm = arm_with();
  Program p(*arm);
  p.line_to({0.35, 0.6, 0.3}).line_to({0.35, 0.6, 0.05}).hand(false);
  const auto v = check(p);
  REQUIRE_FALSE(v.empty());
  CHECK(contains(v[0].message, "(line 3, MOVEL): the tool at (0.350, 0.600, 0.11"));
  CHECK(contains(v[0].message, "enters the left destination (its walls reach z = 0.120 m)"));
}

TEST_CASE("the executor refuses a violating matrix before its first row") {
  auto arm = arm_with();
  Program p(*arm);
  p.line_to({0.5, 0.1, 0.2}).line_to({0.5, 0.1, 0.015}).line_to({0.5, 0.1, 0.2});
  SimulatedClock clock;
  const CellGeometry cell = default_cell();
  auto bus = program::make_dry_run_bus(6);
  Context ctx;
  ctx.instance_name = "dry_run";
  ctx.logger =
      std::make_shared<spdlog::logger>("dry_run", std::make_shared<spdlog::sinks::null_sink_mt>());
  ctx.clock = &clock;
  REQUIRE(bus->configure(ctx, Params()).ok());
  program::Executor::Options options;
  options.arm = arm.get(), options.cell = &cell;
  program::Executor executor(options);
  auto status = executor.run(p.m, *bus, clock);
  REQUIRE_FALSE(status.ok());
  CHECK(status.message().rfind("motion refused, nothing was run:\n  row ", 0) == 0);
  CHECK(contains(status.message(), "allowed away from a grasp point"));
  CHECK(executor.rows_done() == 0);
  CHECK(clock.now() == 0.0);
  auto state = bus->state();
  REQUIRE(state.ok());
  CHECK_FALSE(state->enabled);  // not even INIT ran
}

TEST_CASE("cell.limits is read with the position of each problem") {
  auto ok = program::read_motion_limits(
      YAML::Load("{accelerations: [1, 2, 3, 4, 5, 6], tool_speed: 0.4, table_clearance: 0.05,"
                 " workspace: {min: [-1, -1, 0], max: [1, 1, 1.2]}}"),
      "cell.yaml");
  REQUIRE_MESSAGE(ok.ok(), (ok.ok() ? "" : ok.message()));
  CHECK(ok->accelerations.size() == 6);
  CHECK(ok->tool_speed == 0.4);
  CHECK(ok->workspace_max->z() == 1.2);
  auto bad = program::read_motion_limits(
      YAML::Load("tool_speed: -1\nworkspace: {min: [1, 0, 0], max: [0, 1, 1]}\nspeed: 2\n"
                 "accelerations: [1, x]\n"),
      "cell.yaml");
  REQUIRE_FALSE(bad.ok());
  const std::string m = bad.message();
  CHECK(contains(
      m, "cell.yaml:1:13: error: cell.limits.tool_speed: expected a number from 0.001 to 10"));
  CHECK(contains(
      m, "cell.yaml:2:12: error: cell.limits.workspace: min must be below max on every axis"));
  CHECK(contains(m, "cell.yaml:3:1: error: unknown key 'speed' in cell.limits"));
  CHECK_MESSAGE(contains(m, "cell.yaml:4:20: error: cell.limits.accelerations: expected a number"),
                m);
}
