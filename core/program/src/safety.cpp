#include "sortcell/program/safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "sortcell/kinematics/arm.hpp"

namespace sortcell::program {
namespace {

constexpr double kSampleStep = 0.05;      // rad: most a joint turns between two checked tool points
constexpr int kMaxSamples = 20;           // per row, so huge matrices stay bounded
constexpr double kSpeedTolerance = 1e-3;  // relative: rounding of the compiler's durations
constexpr double kAccelTolerance = 0.05;  // relative: rows sample the profile coarsely

std::string fmt(const char* format, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

double horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

struct HandPoint {
  std::size_t row;
  Eigen::Vector3d tool;
};

class Checker {
 public:
  Checker(const ExecutionMatrix& m, const Kinematics& arm, const CellGeometry& cell,
          const MotionLimits& limits, std::size_t max)
      : m_(m), arm_(arm), cell_(cell), limits_(limits), joints_(arm.joints()), max_(max) {
    std::tie(box_min_, box_max_) = workspace_of(cell, limits);
    table_z_ = cell.table_min.z();
    std::optional<Eigen::Vector3d> tool;
    for (std::size_t i = 0; i < m.rows.size(); ++i) {
      const MatrixRow& r = m.rows[i];
      if (moves(r)) tool = arm.forward(r.joints).translation();
      if (r.check_code == kCheckHand && tool) hands_.push_back({i, *tool});
    }
  }

  std::vector<Violation> run() {
    const std::size_t n = joints_.size();
    std::optional<std::vector<double>> previous;
    std::vector<double> velocity_before(n, 0.0);  // of the row before, within one blended motion
    double duration_before = 0.0;
    for (std::size_t i = 0; i < m_.rows.size() && out_.size() < max_; ++i) {
      const MatrixRow& r = m_.rows[i];
      if (!moves(r)) continue;
      if (r.joints.size() != n) continue;  // validate() reports it
      if (!within_limits(i, r)) {
        previous.reset();
        continue;
      }
      const bool continues = i > 0 && blends_into_next(m_, i - 1);
      if (!continues) {
        std::fill(velocity_before.begin(), velocity_before.end(), 0.0);
        duration_before = 0.0;
      }
      if (!path_clear(i, previous, r.joints)) {
        previous = r.joints;
        continue;
      }
      if (previous && r.duration > 0) {
        std::vector<double> velocity(n);
        for (std::size_t j = 0; j < n; ++j)
          velocity[j] = (r.joints[j] - (*previous)[j]) / r.duration;
        const bool blended = continues || blends_into_next(m_, i);
        if (speeds_ok(i, *previous, r, velocity) && blended) {
          accelerations_ok(i, velocity, velocity_before, r.duration, duration_before,
                           !blends_into_next(m_, i));
        }
        velocity_before = velocity, duration_before = r.duration;
      }
      previous = r.joints;
    }
    return std::move(out_);
  }

 private:
  static bool moves(const MatrixRow& r) {
    return (r.check_code == kCheckMove || r.check_code == kCheckInit) && !r.joints.empty();
  }

  void refuse(std::size_t i, const std::string& why) {
    if (out_.size() < max_) out_.push_back({i, row_name(i, m_.rows[i]) + ": " + why});
  }

  bool within_limits(std::size_t i, const MatrixRow& r) {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const JointLimit& l = joints_[j];
      if (r.joints[j] < l.lower - 1e-9 || r.joints[j] > l.upper + 1e-9) {
        refuse(i, "joint " + std::to_string(j + 1) + " (" + l.name + ") at " +
                      fmt("%.1f degrees is beyond its limits (%.1f", r.joints[j] * 180 / M_PI,
                          l.lower * 180 / M_PI) +
                      fmt(" to %.1f degrees)", l.upper * 180 / M_PI));
        return false;
      }
    }
    return true;
  }

  // Tool points along the joint-space path of row i (its target alone for the first row).
  bool path_clear(std::size_t i, const std::optional<std::vector<double>>& from,
                  const std::vector<double>& to) {
    int steps = 1;
    if (from) {
      double widest = 0;
      for (std::size_t j = 0; j < to.size(); ++j)
        widest = std::max(widest, std::abs(to[j] - (*from)[j]));
      steps = std::clamp(static_cast<int>(std::ceil(widest / kSampleStep)), 1, kMaxSamples);
    }
    std::vector<double> q(to.size());
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      for (std::size_t j = 0; j < to.size(); ++j)
        q[j] = from ? (*from)[j] + t * (to[j] - (*from)[j]) : to[j];
      if (!point_clear(i, arm_.forward(q).translation())) return false;
    }
    return true;
  }

  bool point_clear(std::size_t i, const Eigen::Vector3d& p) {
    const std::string at = "the tool at " + kinematics::format_point(p);
    if (p.z() < table_z_ - 1e-6) {
      refuse(i, at + fmt(" would go into the table (its top is at z = %.3f m)", table_z_));
      return false;
    }
    for (int k = 0; k < 3; ++k) {
      if (p[k] < box_min_[k] - 1e-6 || p[k] > box_max_[k] + 1e-6) {
        refuse(i, at + " leaves the workspace " + kinematics::format_point(box_min_) + " to " +
                      kinematics::format_point(box_max_));
        return false;
      }
    }
    if (p.z() < table_z_ + limits_.table_clearance - 1e-6 && !near_hand(i, p)) {
      refuse(i, at + fmt(" is %.3f m above the table, lower than the %.3f m allowed away from a "
                         "grasp point",
                         p.z() - table_z_, limits_.table_clearance));
      return false;
    }
    if (const DestinationSlot* slot = destination_containing(cell_, limits_, p)) {
      refuse(i, at + " enters the " + slot->location + " destination" +
                    fmt(" (its walls reach z = %.3f m)",
                        slot->position.z() + limits_.destination_height));
      return false;
    }
    return true;
  }

  // Near the point where the gripper next closes or opens, or last did.
  bool near_hand(std::size_t i, const Eigen::Vector3d& p) const {
    const auto next =
        std::find_if(hands_.begin(), hands_.end(), [&](const HandPoint& h) { return h.row > i; });
    if (next != hands_.end() && horizontal(next->tool, p) <= limits_.grasp_radius) return true;
    if (next != hands_.begin()) {
      const auto last = std::prev(next);
      if (last->row < i && horizontal(last->tool, p) <= limits_.grasp_radius) return true;
    }
    return false;
  }

  bool speeds_ok(std::size_t i, const std::vector<double>& from, const MatrixRow& r,
                 const std::vector<double>& velocity) {
    for (std::size_t j = 0; j < velocity.size(); ++j) {
      const double allowed = joints_[j].velocity * (1 + kSpeedTolerance) + 1e-9;
      if (std::abs(velocity[j]) > allowed) {
        refuse(i, "joint " + std::to_string(j + 1) + " (" + joints_[j].name + ") would turn at " +
                      fmt("%.2f rad/s, above its limit of %.2f rad/s", std::abs(velocity[j]),
                          joints_[j].velocity));
        return false;
      }
    }
    const double tool =
        (arm_.forward(r.joints).translation() - arm_.forward(from).translation()).norm() /
        r.duration;
    if (tool > limits_.tool_speed * (1 + kSpeedTolerance) + 1e-9) {
      refuse(i, fmt("the tool would move at %.2f m/s, above the cell's limit of %.2f m/s", tool,
                    limits_.tool_speed));
      return false;
    }
    return true;
  }

  // Within a blended motion the speed changes from row to row; from rest at its
  // start and to rest at its end.
  void accelerations_ok(std::size_t i, const std::vector<double>& v,
                        const std::vector<double>& before, double dt, double dt_before, bool last) {
    for (std::size_t j = 0; j < v.size(); ++j) {
      const double span = 0.5 * (dt + dt_before);
      double a = span > 0 ? std::abs(v[j] - before[j]) / span : 0.0;
      if (last) a = std::max(a, std::abs(v[j]) / (0.5 * dt));
      const double allowed = joints_[j].acceleration * (1 + kAccelTolerance) + 1e-6;
      if (a > allowed) {
        refuse(
            i,
            "joint " + std::to_string(j + 1) + " (" + joints_[j].name + ") would accelerate at " +
                fmt("%.2f rad/s^2, above its limit of %.2f rad/s^2", a, joints_[j].acceleration));
        return;
      }
    }
  }

  const ExecutionMatrix& m_;
  const Kinematics& arm_;
  const CellGeometry& cell_;
  const MotionLimits& limits_;
  std::vector<JointLimit> joints_;
  std::size_t max_;
  Eigen::Vector3d box_min_, box_max_;
  double table_z_ = 0.0;
  std::vector<HandPoint> hands_;
  std::vector<Violation> out_;
};

}  // namespace

std::string row_name(std::size_t index, const MatrixRow& row) {
  std::string s = "row " + std::to_string(index + 1);
  if (row.source_line > 0) s += " (line " + std::to_string(row.source_line);
  if (!row.note.empty()) s += (row.source_line > 0 ? ", " : " (") + row.note;
  if (row.source_line > 0 || !row.note.empty()) s += ")";
  return s;
}

bool blends_into_next(const ExecutionMatrix& m, std::size_t i) {
  if (i + 1 >= m.rows.size()) return false;
  const MatrixRow &a = m.rows[i], &b = m.rows[i + 1];
  return a.check_code == kCheckMove && b.check_code == kCheckMove && a.source_line > 0 &&
         a.source_line == b.source_line && a.duration > 0 && b.duration > 0;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> workspace_of(const CellGeometry& cell,
                                                         const MotionLimits& limits) {
  Eigen::Vector3d lo = cell.table_min.cwiseMin(cell.table_max).cwiseMin(cell.home);
  Eigen::Vector3d hi = cell.table_min.cwiseMax(cell.table_max).cwiseMax(cell.home);
  for (const auto& s : cell.slots) lo = lo.cwiseMin(s.position), hi = hi.cwiseMax(s.position);
  const double table_z = cell.table_min.z();
  hi.z() = std::max(hi.z(), table_z + cell.safe_height);
  lo -= Eigen::Vector3d(0.3, 0.3, 0.0), hi += Eigen::Vector3d(0.3, 0.3, 0.5);
  lo.z() = table_z;
  return {limits.workspace_min.value_or(lo), limits.workspace_max.value_or(hi)};
}

Result<MotionLimits> read_motion_limits(const YAML::Node& node, const std::string& file) {
  MotionLimits out;
  if (!node || node.IsNull()) return out;
  std::string errors;
  auto problem = [&](const YAML::Node& at, const std::string& message) {
    const YAML::Mark m = at.Mark();
    Diagnostic d{file, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, message};
    if (!errors.empty()) errors += '\n';
    errors += d.format();
  };
  auto number = [&](const YAML::Node& n, const std::string& what, double lo,
                    double hi) -> std::optional<double> {
    double v = std::nan("");
    try {
      if (n.IsScalar()) v = n.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!(v >= lo && v <= hi)) {
      problem(n, "cell.limits." + what + fmt(": expected a number from %g to %g", lo, hi));
      return std::nullopt;
    }
    return v;
  };
  auto point = [&](const YAML::Node& n, const std::string& what) -> std::optional<Eigen::Vector3d> {
    if (!n.IsSequence() || n.size() != 3) {
      problem(n, "cell.limits." + what + ": expected a list of 3 numbers [x, y, z]");
      return std::nullopt;
    }
    Eigen::Vector3d p;
    for (std::size_t k = 0; k < 3; ++k) {
      auto v = number(n[k], what, -100, 100);
      if (!v) return std::nullopt;
      p[static_cast<int>(k)] = *v;
    }
    return p;
  };
  if (!node.IsMap()) {
    problem(node,
            "cell.limits must be a map (accelerations, tool_speed, workspace, "
            "table_clearance, grasp_radius, destination_size, destination_height)");
    return make_error(errors);
  }
  const std::map<std::string, std::pair<double*, std::pair<double, double>>> scalars{
      {"tool_speed", {&out.tool_speed, {0.001, 10.0}}},
      {"table_clearance", {&out.table_clearance, {0.0, 0.5}}},
      {"grasp_radius", {&out.grasp_radius, {0.0, 0.5}}},
      {"destination_size", {&out.destination_size, {0.0, 5.0}}},
      {"destination_height", {&out.destination_height, {0.0, 5.0}}},
  };
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>("");
    if (auto it = scalars.find(key); it != scalars.end()) {
      const auto [lo, hi] = it->second.second;
      if (auto v = number(kv.second, key, lo, hi)) *it->second.first = *v;
    } else if (key == "accelerations") {
      if (!kv.second.IsSequence() || kv.second.size() == 0) {
        problem(kv.second, "cell.limits.accelerations: expected a list of rad/s^2, one per joint");
        continue;
      }
      out.accelerations.clear();
      for (const auto& a : kv.second) {
        if (auto v = number(a, "accelerations", 0.001, 1000)) out.accelerations.push_back(*v);
      }
    } else if (key == "workspace") {
      const YAML::Node w = kv.second;
      if (!w.IsMap() || !w["min"] || !w["max"] || w.size() != 2) {
        problem(w, "cell.limits.workspace: expected {min: [x, y, z], max: [x, y, z]}");
        continue;
      }
      auto lo = point(w["min"], "workspace.min");
      auto hi = point(w["max"], "workspace.max");
      if (lo && hi) {
        if ((lo->array() >= hi->array()).any()) {
          problem(w, "cell.limits.workspace: min must be below max on every axis");
        } else {
          out.workspace_min = lo, out.workspace_max = hi;
        }
      }
    } else {
      problem(kv.first, "unknown key '" + key +
                            "' in cell.limits (known: accelerations, destination_height, "
                            "destination_size, grasp_radius, table_clearance, tool_speed, "
                            "workspace)");
    }
  }
  if (!errors.empty()) return make_error(errors);
  return out;
}

Result<MotionLimits> read_cell_limits(const YAML::Node& root, const std::string& file) {
  if (!root.IsMap() || !root["cell"] || !root["cell"].IsMap()) return MotionLimits{};
  return read_motion_limits(root["cell"]["limits"], file);
}

const DestinationSlot* destination_containing(const CellGeometry& cell, const MotionLimits& limits,
                                              const Eigen::Vector3d& p, double margin) {
  const double half = 0.5 * limits.destination_size + margin;
  for (const auto& slot : cell.slots) {
    const Eigen::Vector3d& c = slot.position;
    if (std::abs(p.x() - c.x()) < half && std::abs(p.y() - c.y()) < half &&
        p.z() < c.z() + limits.destination_height - 1e-6 && p.z() > c.z() - 1e-6)
      return &slot;
  }
  return nullptr;
}

std::vector<Violation> check_motion(const ExecutionMatrix& matrix, const Kinematics& arm,
                                    const CellGeometry& cell, const MotionLimits& limits,
                                    std::size_t max_violations) {
  return Checker(matrix, arm, cell, limits, max_violations).run();
}

}  // namespace sortcell::program
