#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "sortcell/kinematics/arm.hpp"

using sortcell::kinematics::format_point;
using sortcell::kinematics::interpolate_line;
using sortcell::kinematics::load_arm;
using sortcell::kinematics::solve_path;
using sortcell::kinematics::tool_down;

namespace {

std::unique_ptr<sortcell::Kinematics> default_arm() {
  auto arm = load_arm(SORTCELL_ARM_URDF);
  REQUIRE_MESSAGE(arm.ok(), (arm.ok() ? "" : arm.message()));
  return std::move(*arm);
}

std::vector<double> home_seed() { return {0.0, 0.3, 1.6, 0.0, 1.2, 0.0}; }

double pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double angle_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() /
             ("sortcell_kin_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("the default arm has six limited joints and stands straight up at zero") {
  auto arm = default_arm();
  const auto joints = arm->joints();
  REQUIRE(joints.size() == 6);
  for (const auto& j : joints) {
    CHECK(j.lower < j.upper);
    CHECK(j.velocity > 0);
  }
  CHECK(joints[0].name == "joint_1");
  const auto top = arm->forward(std::vector<double>(6, 0.0));
  CHECK(top.translation().isApprox(Eigen::Vector3d(0, 0, 1.67), 1e-9));
  CHECK(top.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
}

TEST_CASE("accelerations from the config replace the default and are checked") {
  auto arm = load_arm(SORTCELL_ARM_URDF, "base_link", "tool0", {1, 2, 3, 4, 5, 6});
  REQUIRE(arm.ok());
  CHECK((*arm)->joints()[5].acceleration == 6.0);
  auto wrong = load_arm(SORTCELL_ARM_URDF, "base_link", "tool0", {1, 2});
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.message().find("2 acceleration limits given for 6 joints") != std::string::npos);
  auto negative = load_arm(SORTCELL_ARM_URDF, "base_link", "tool0", {1, 2, 3, -4, 5, 6});
  REQUIRE_FALSE(negative.ok());
  CHECK(negative.message().find("joint_4") != std::string::npos);
}

TEST_CASE("IK round trips on random reachable poses") {
  auto arm = default_arm();
  const auto joints = arm->joints();
  std::mt19937 random(7);
  int solved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<double> q(6);
    for (int i = 0; i < 6; ++i) {
      // Stay a little inside the limits so the pose is reachable without touching them.
      std::uniform_real_distribution<double> u(0.9 * joints[i].lower, 0.9 * joints[i].upper);
      q[i] = u(random);
    }
    const auto target = arm->forward(q);
    std::vector<double> seed(6);
    for (int i = 0; i < 6; ++i) seed[i] = std::clamp(q[i] + 0.4, joints[i].lower, joints[i].upper);
    auto solution = arm->inverse(target, seed);
    REQUIRE_MESSAGE(solution.ok(), (solution.ok() ? "" : solution.message()));
    const auto reached = arm->forward(*solution);
    CHECK(pose_error(reached, target) < 1e-4);
    CHECK(angle_error(reached, target) < 1e-3);
    for (int i = 0; i < 6; ++i) {
      CHECK((*solution)[i] >= joints[i].lower);
      CHECK((*solution)[i] <= joints[i].upper);
    }
    ++solved;
  }
  CHECK(solved == 60);
}

TEST_CASE("IK returns the seed's own solution when the seed solves the pose") {
  auto arm = default_arm();
  const std::vector<double> q{0.4, 0.6, 1.3, -0.2, 1.0, 0.3};
  auto solution = arm->inverse(arm->forward(q), q);
  REQUIRE(solution.ok());
  for (int i = 0; i < 6; ++i) CHECK((*solution)[i] == doctest::Approx(q[i]).epsilon(1e-4));
}

TEST_CASE("the table and every slot are reachable with the gripper pointing down") {
  auto arm = default_arm();
  std::vector<Eigen::Vector3d> points;
  for (double x = 0.25; x <= 0.851; x += 0.15) {
    for (double y = -0.45; y <= 0.451; y += 0.15) {
      for (double z : {0.02, 0.15, 0.30}) points.emplace_back(x, y, z);
    }
  }
  for (const Eigen::Vector3d& slot :
       {Eigen::Vector3d(0.35, 0.65, 0), Eigen::Vector3d(0.35, -0.65, 0),
        Eigen::Vector3d(-0.45, 0, 0), Eigen::Vector3d(0.95, 0, 0)}) {
    points.push_back(slot + Eigen::Vector3d(0, 0, 0.15));
    points.push_back(slot + Eigen::Vector3d(0, 0, 0.30));
  }
  for (const auto& p : points) {
    for (double yaw : {0.0, 1.2}) {
      const auto target = tool_down(p, yaw);
      auto q = arm->inverse(target, home_seed());
      REQUIRE_MESSAGE(q.ok(), format_point(p)
                                  << " yaw " << yaw << ": " << (q.ok() ? "" : q.message()));
      CHECK(pose_error(arm->forward(*q), target) < 1e-4);
      CHECK(arm->forward(*q).linear().col(2).z() == doctest::Approx(-1.0).epsilon(1e-6));
    }
  }
}

TEST_CASE("unreachable points are refused with their coordinates") {
  auto arm = default_arm();
  auto far = arm->inverse(tool_down({1.60, 0.60, 0.10}), home_seed());
  REQUIRE_FALSE(far.ok());
  CHECK(far.message().find("(1.600, 0.600, 0.100) is out of reach") != std::string::npos);
  // Inside the sphere but not with the gripper down: below the floor, under the base.
  auto under = arm->inverse(tool_down({0.05, 0.0, -0.60}), home_seed());
  REQUIRE_FALSE(under.ok());
  CHECK(under.message().find("(0.050, 0.000, -0.600)") != std::string::npos);
  Eigen::Isometry3d nan = tool_down({0.5, 0, 0.2});
  nan.translation().x() = std::nan("");
  CHECK_FALSE(arm->inverse(nan, home_seed()).ok());
  CHECK_FALSE(arm->inverse(tool_down({0.5, 0, 0.2}), {0.0, 1.0}).ok());
}

TEST_CASE("a straight line is sampled on the line and solved without jumps") {
  const auto a = tool_down({0.35, -0.30, 0.10});
  const auto b = tool_down({0.75, 0.25, 0.25}, 0.5);
  const auto poses = interpolate_line(a, b, 0.01, 0.02);
  const double length = (b.translation() - a.translation()).norm();
  REQUIRE(poses.size() >= static_cast<std::size_t>(std::ceil(length / 0.01)));
  CHECK(poses.back().isApprox(b));
  const Eigen::Vector3d dir = (b.translation() - a.translation()).normalized();
  Eigen::Vector3d previous = a.translation();
  for (const auto& p : poses) {
    const Eigen::Vector3d v = p.translation() - a.translation();
    CHECK((v - v.dot(dir) * dir).norm() < 1e-9);
    CHECK((p.translation() - previous).norm() <= 0.01 + 1e-12);
    previous = p.translation();
  }

  auto arm = default_arm();
  auto start = arm->inverse(a, home_seed());
  REQUIRE(start.ok());
  auto path = solve_path(*arm, poses, *start);
  REQUIRE_MESSAGE(path.ok(), (path.ok() ? "" : path.message()));
  REQUIRE(path->size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CHECK(pose_error(arm->forward((*path)[i]), poses[i]) < 1e-4);
  }
  CHECK(interpolate_line(a, a, 0.01).size() == 1);
}

TEST_CASE("bad URDF files get errors naming the file") {
  auto missing = load_arm("/nonexistent/arm.urdf");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.message().find("/nonexistent/arm.urdf: error: no such URDF file") !=
        std::string::npos);

  auto junk = temp_file("junk.urdf", "\x01\x02 not xml at all <<<");
  auto bad = load_arm(junk);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find(junk.string() + ": error: not a valid URDF") != std::string::npos);

  auto no_tool = load_arm(SORTCELL_ARM_URDF, "base_link", "gripper_tip");
  REQUIRE_FALSE(no_tool.ok());
  CHECK(no_tool.message().find("no link named 'gripper_tip'") != std::string::npos);

  auto inverted = load_arm(SORTCELL_ARM_URDF, "tool0", "base_link");
  REQUIRE_FALSE(inverted.ok());
  CHECK(inverted.message().find("is not below") != std::string::npos);

  auto unlimited = temp_file("nolimit.urdf", R"(<robot name="r">
  <link name="base_link"/><link name="tool0"/>
  <joint name="j" type="prismatic"><parent link="base_link"/><child link="tool0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0" velocity="1" effort="1"/></joint>
</robot>)");
  auto nolimit = load_arm(unlimited);
  REQUIRE_FALSE(nolimit.ok());
  CHECK(nolimit.message().find("joint 'j' needs a <limit> with lower < upper") !=
        std::string::npos);
  std::filesystem::remove_all(junk.parent_path());
  std::filesystem::remove_all(unlimited.parent_path());
}
