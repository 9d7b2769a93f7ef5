#include "sortcell/kinematics/arm.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>

namespace sortcell::kinematics {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kPositionTolerance = 1e-5;     // m: a solution must land this close
constexpr double kOrientationTolerance = 1e-4;  // rad
constexpr int kRestarts = 16;

// urdfdom reports problems through console_bridge; this collects them for the error message.
class CollectingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

KDL::Frame to_kdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& m = t.linear();
  return KDL::Frame(KDL::Rotation(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0),
                                  m(2, 1), m(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

bool finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

class Arm final : public Kinematics {
 public:
  Arm(KDL::Chain chain, std::vector<JointLimit> limits, std::vector<bool> revolute)
      : chain_(std::move(chain)),
        limits_(std::move(limits)),
        revolute_(std::move(revolute)),
        fk_(chain_),
        ik_(chain_, weights(), 1e-12, 500, 1e-15) {
    for (const auto& segment : chain_.segments) reach_ += segment.getFrameToTip().p.Norm();
  }

  std::vector<JointLimit> joints() const override { return limits_; }

  Eigen::Isometry3d forward(const std::vector<double>& q) const override {
    KDL::JntArray in(chain_.getNrOfJoints());
    for (unsigned i = 0; i < in.rows() && i < q.size(); ++i) in(i) = q[i];
    KDL::Frame out;
    std::lock_guard lock(mutex_);
    fk_.JntToCart(in, out);
    return to_eigen(out);
  }

  Result<std::vector<double>> inverse(const Eigen::Isometry3d& target,
                                      const std::vector<double>& seed) const override {
    const std::size_t n = limits_.size();
    if (!finite(target)) return make_error("the target pose is not a finite number");
    const Eigen::Vector3d p = target.translation();
    if (seed.size() != n) {
      return make_error("the seed has " + std::to_string(seed.size()) +
                        " joint values, the arm has " + std::to_string(n));
    }
    if (p.norm() > reach_) {
      std::ostringstream s;
      s.precision(2);
      s << std::fixed << format_point(p) << " is out of reach (the arm reaches " << reach_
        << " m from its base)";
      return make_error(s.str());
    }
    const KDL::Frame goal = to_kdl(target);
    std::lock_guard lock(mutex_);

    // The seed itself first: a small step (a line, a nearby point) converges to the nearest branch.
    std::optional<std::vector<double>> best;
    double best_distance = std::numeric_limits<double>::infinity();
    auto consider = [&](const std::vector<double>& start) {
      auto q = solve_from(start, goal, seed);
      if (!q) return;
      const double d = distance(*q, seed);
      if (d < best_distance) best_distance = d, best = std::move(q);
    };
    std::vector<double> start = clamped(seed);
    consider(start);
    if (best && max_step(*best, seed) < 0.3) return *best;

    // Restarts: the seed turned towards the target, then random configurations
    // (a fixed generator, so the same question gets the same answer).
    if (n > 0 && revolute_[0]) {
      for (double turn : {0.0, M_PI}) {
        std::vector<double> s = start;
        s[0] = std::atan2(p.y(), p.x()) + turn;
        consider(clamped(s));
      }
    }
    std::mt19937 random(20260523u);
    for (int r = 0; r < kRestarts; ++r) {
      std::vector<double> s(n);
      for (std::size_t i = 0; i < n; ++i) {
        std::uniform_real_distribution<double> u(limits_[i].lower, limits_[i].upper);
        s[i] = u(random);
      }
      consider(s);
    }
    if (best) return *best;
    return make_error(format_point(p) +
                      " is out of reach: no joint solution within the limits reaches it with the "
                      "gripper in that orientation");
  }

 private:
  static Eigen::Matrix<double, 6, 1> weights() {
    Eigen::Matrix<double, 6, 1> l;
    l << 1, 1, 1, 0.3, 0.3, 0.3;  // 1 m ~ 3.3 rad: orientation matters, position a bit more
    return l;
  }

  std::vector<double> clamped(std::vector<double> q) const {
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i])) q[i] = 0.5 * (limits_[i].lower + limits_[i].upper);
      q[i] = std::clamp(q[i], limits_[i].lower, limits_[i].upper);
    }
    return q;
  }

  // One LMA run; the result within limits (revolute joints moved by whole turns
  // towards the seed), checked against the goal with FK.
  std::optional<std::vector<double>> solve_from(const std::vector<double>& start,
                                                const KDL::Frame& goal,
                                                const std::vector<double>& seed) const {
    const unsigned n = chain_.getNrOfJoints();
    KDL::JntArray init(n), out(n);
    for (unsigned i = 0; i < n; ++i) init(i) = start[i];
    ik_.CartToJnt(init, goal, out);  // its return code is not trusted: FK decides below
    std::vector<double> q(n);
    for (unsigned i = 0; i < n; ++i) {
      double v = out(i);
      if (!std::isfinite(v)) return std::nullopt;
      if (revolute_[i]) {
        // Whole turns: the in-limit value nearest to the seed.
        const double base = v - kTwoPi * std::round((v - seed[i]) / kTwoPi);
        double chosen = std::numeric_limits<double>::quiet_NaN();
        for (double c : {base, base - kTwoPi, base + kTwoPi}) {
          if (c < limits_[i].lower - 1e-9 || c > limits_[i].upper + 1e-9) continue;
          if (std::isnan(chosen) || std::abs(c - seed[i]) < std::abs(chosen - seed[i])) chosen = c;
        }
        if (std::isnan(chosen)) return std::nullopt;
        v = std::clamp(chosen, limits_[i].lower, limits_[i].upper);
      } else if (v < limits_[i].lower - 1e-9 || v > limits_[i].upper + 1e-9) {
        return std::nullopt;
      }
      q[i] = v;
    }
    KDL::JntArray check(n);
    for (unsigned i = 0; i < n; ++i) check(i) = q[i];
    KDL::Frame reached;
    fk_.JntToCart(check, reached);
    const KDL::Twist err = KDL::diff(reached, goal);
    if (err.vel.Norm() > kPositionTolerance || err.rot.Norm() > kOrientationTolerance) {
      return std::nullopt;
    }
    return q;
  }

  static double distance(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return s;
  }
  static double max_step(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
  }

  KDL::Chain chain_;
  std::vector<JointLimit> limits_;
  std::vector<bool> revolute_;
  double reach_ = 0.0;
  mutable std::mutex mutex_;  // KDL solvers keep scratch state
  mutable KDL::ChainFkSolverPos_recursive fk_;
  mutable KDL::ChainIkSolverPos_LMA ik_;
};

Result<std::string> read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return make_error(path.string() + ": error: no such URDF file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) return make_error(path.string() + ": error: cannot read the file");
  return s.str();
}

}  // namespace

Result<std::unique_ptr<Kinematics>> load_arm(const std::filesystem::path& urdf,
                                             const std::string& base_link,
                                             const std::string& tool_link) {
  return load_arm(urdf, base_link, tool_link, {});
}

Result<std::unique_ptr<Kinematics>> load_arm(const std::filesystem::path& urdf,
                                             const std::string& base_link,
                                             const std::string& tool_link,
                                             const std::vector<double>& accelerations) {
  const std::string file = urdf.string();
  auto xml = read_file(urdf);
  if (!xml) return xml.error();

  urdf::ModelInterfaceSharedPtr model;
  std::string problems;
  {
    static std::mutex console_mutex;  // console_bridge's handler is process-wide
    std::lock_guard lock(console_mutex);
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    model = urdf::parseURDF(*xml);
    console_bridge::restorePreviousOutputHandler();
    problems = handler.text();
  }
  if (!model) {
    return make_error(file + ": error: not a valid URDF" +
                      (problems.empty() ? std::string() : " (" + problems + ")"));
  }
  if (!model->getLink(base_link)) {
    return make_error(file + ": error: no link named '" + base_link + "' (the base link)");
  }
  auto tool = model->getLink(tool_link);
  if (!tool) return make_error(file + ": error: no link named '" + tool_link + "' (the tool link)");

  // Walk from the tool up to the base, then build the KDL chain base -> tool.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tool; link && link->name != base_link;
       link = link->getParent()) {
    path.push_back(link);
  }
  if (path.empty() && tool_link != base_link) {
    return make_error(file + ": error: '" + tool_link + "' is not below '" + base_link + "'");
  }
  if (!path.empty() && (!path.back()->getParent() || path.back()->getParent()->name != base_link)) {
    return make_error(file + ": error: '" + tool_link + "' is not below '" + base_link + "'");
  }
  std::reverse(path.begin(), path.end());

  KDL::Chain chain;
  std::vector<JointLimit> limits;
  std::vector<bool> revolute;
  for (const auto& link : path) {
    const auto& j = link->parent_joint;
    const KDL::Frame origin = to_kdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis = origin.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint;
    switch (j->type) {
      case urdf::Joint::FIXED:
        joint = KDL::Joint(j->name, KDL::Joint::None);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        joint = KDL::Joint(j->name, origin.p, axis, KDL::Joint::RotAxis);
        break;
      case urdf::Joint::PRISMATIC:
        joint = KDL::Joint(j->name, origin.p, axis, KDL::Joint::TransAxis);
        break;
      default:
        return make_error(file + ": error: joint '" + j->name +
                          "' is of a type a serial arm cannot have (floating or planar)");
    }
    chain.addSegment(KDL::Segment(link->name, joint, origin));
    if (j->type == urdf::Joint::FIXED) continue;

    JointLimit limit;
    limit.name = j->name;
    if (j->type == urdf::Joint::CONTINUOUS) {
      limit.lower = -kTwoPi, limit.upper = kTwoPi;
    } else if (!j->limits || !(j->limits->upper > j->limits->lower)) {
      return make_error(file + ": error: joint '" + j->name +
                        "' needs a <limit> with lower < upper");
    } else {
      limit.lower = j->limits->lower, limit.upper = j->limits->upper;
    }
    if (!j->limits || !(j->limits->velocity > 0)) {
      return make_error(file + ": error: joint '" + j->name + "' needs a <limit> velocity > 0");
    }
    limit.velocity = j->limits->velocity;
    limits.push_back(limit);
    revolute.push_back(j->type != urdf::Joint::PRISMATIC);
  }
  if (limits.empty()) return make_error(file + ": error: the chain has no moving joint");

  if (!accelerations.empty() && accelerations.size() != limits.size()) {
    return make_error(file + ": error: " + std::to_string(accelerations.size()) +
                      " acceleration limits given for " + std::to_string(limits.size()) +
                      " joints");
  }
  for (std::size_t i = 0; i < accelerations.size(); ++i) {
    if (!(accelerations[i] > 0) || !std::isfinite(accelerations[i])) {
      return make_error("the acceleration limit of joint '" + limits[i].name +
                        "' must be a positive number");
    }
    limits[i].acceleration = accelerations[i];
  }
  return std::unique_ptr<Kinematics>(
      std::make_unique<Arm>(std::move(chain), std::move(limits), std::move(revolute)));
}

Eigen::Isometry3d tool_down(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = position;
  return t;
}

std::vector<Eigen::Isometry3d> interpolate_line(const Eigen::Isometry3d& from,
                                                const Eigen::Isometry3d& to, double max_step,
                                                double max_turn) {
  const Eigen::Vector3d a = from.translation(), b = to.translation();
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  const double length = (b - a).norm();
  const double turn = qa.angularDistance(qb);
  double steps = 1.0;
  if (max_step > 0) steps = std::max(steps, std::ceil(length / max_step));
  if (max_turn > 0) steps = std::max(steps, std::ceil(turn / max_turn));
  if (!std::isfinite(steps)) steps = 1.0;
  const int n = static_cast<int>(std::min(steps, 100000.0));  // bounded, whatever the input
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(n);
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = qa.slerp(s, qb).toRotationMatrix();
    t.translation() = a + s * (b - a);
    poses.push_back(i == n ? to : t);
  }
  return poses;
}

Result<std::vector<std::vector<double>>> solve_path(const Kinematics& arm,
                                                    const std::vector<Eigen::Isometry3d>& poses,
                                                    const std::vector<double>& seed,
                                                    double max_jump) {
  std::vector<std::vector<double>> out;
  out.reserve(poses.size());
  std::vector<double> previous = seed;
  for (const auto& pose : poses) {
    auto q = arm.inverse(pose, previous);
    if (!q) return q.error();
    for (std::size_t i = 0; i < q->size(); ++i) {
      if (std::abs((*q)[i] - previous[i]) > max_jump) {
        return make_error("the straight line passes " + format_point(pose.translation()) +
                          ", where the arm would have to turn its joint " + std::to_string(i + 1) +
                          " abruptly (a singularity or a joint limit on the way)");
      }
    }
    previous = *q;
    out.push_back(std::move(*q));
  }
  return out;
}

std::string format_point(const Eigen::Vector3d& p) {
  // No "-0.000": a coordinate that rounds to zero is zero.
  auto shown = [](double v) { return std::abs(v) < 0.0005 ? 0.0 : v; };
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", shown(p.x()), shown(p.y()), shown(p.z()));
  return buf;
}

}  // namespace sortcell::kinematics
