#include "compiler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "sortcell/kinematics/arm.hpp"

namespace sortcell::robot_language {
namespace {

constexpr double kMaxRowJump = 0.5;  // rad: more between two rows of a line is a branch flip

// A normalised trapezoid s(t): 0 -> 1 in T seconds, accelerating for ta.
struct Profile {
  double T = 0.0, ta = 0.0;
  double at(double t) const {
    if (T <= 0) return 1.0;
    const double vn = 1.0 / (T - ta), an = vn / ta;
    if (t <= 0) return 0.0;
    if (t >= T) return 1.0;
    if (t < ta) return 0.5 * an * t * t;
    if (t <= T - ta) return 0.5 * an * ta * ta + vn * (t - ta);
    return 1.0 - 0.5 * an * (T - t) * (T - t);
  }
};

// The time-optimal trapezoid of one axis moving `d` with limits v, a.
Profile single(double d, double v, double a) {
  if (d <= 0) return {};
  if (d >= v * v / a) return {d / v + v / a, v / a};
  const double ta = std::sqrt(d / a);
  return {2 * ta, ta};
}

// One profile that all axes follow (synchronised): the slowest axis sets the
// shape, then time stretches until every axis is within its limits.
Profile synchronised(const std::vector<double>& d, const std::vector<double>& v,
                     const std::vector<double>& a) {
  Profile p;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Profile own = single(d[i], v[i], a[i]);
    if (own.T > p.T) p = own;
  }
  if (p.T <= 0) return p;
  double k = 1.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double vn = 1.0 / (p.T - p.ta), an = vn / p.ta;
    k = std::max({k, d[i] * vn / v[i], std::sqrt(d[i] * an / a[i])});
  }
  p.T *= k, p.ta *= k;
  return p;
}

// One diagnostic a line, as LanguageBackend::compile promises.
std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string all;
  for (const auto& d : diagnostics) {
    if (!all.empty()) all += '\n';
    all += d.format();
  }
  return all;
}

class Compiler {
 public:
  Compiler(const Kinematics* arm, const CompileOptions& options, const std::string& file)
      : arm_(arm), options_(options), file_(file) {
    if (arm_) limits_ = arm_->joints();
  }

  Result<ExecutionMatrix> run(const std::vector<Instruction>& program) {
    for (const auto& ins : program) {
      if (stopped_) break;
      step(ins);
    }
    if (!errors_.empty()) {
      return make_error(join(errors_));
    }
    return std::move(matrix_);
  }

 private:
  void error(const Instruction& ins, std::string message, int column = 0) {
    if (errors_.size() >= 100) {
      stopped_ = true;
      return;
    }
    errors_.push_back({file_, ins.line, column > 0 ? column : 1, std::move(message)});
  }

  bool add(MatrixRow row) {
    if (matrix_.rows.size() >= options_.max_rows) {
      errors_.push_back({file_, row.source_line, 1,
                         "the execution matrix would exceed " + std::to_string(options_.max_rows) +
                             " rows; split the program"});
      stopped_ = true;
      return false;
    }
    matrix_.rows.push_back(std::move(row));
    return true;
  }

  MatrixRow row(int code, const Instruction& ins) const {
    MatrixRow r;
    r.check_code = code;
    r.source_line = ins.line;
    r.note = ins.text;
    return r;
  }

  bool need_arm(const Instruction& ins) {
    if (arm_ && current_) return true;
    error(ins,
          arm_ ? "motion before INIT" : "this cell has no arm: " + ins.text + " needs kinematics");
    return false;
  }

  void step(const Instruction& ins) {
    using K = Instruction::Kind;
    switch (ins.kind) {
      case K::Init: {
        MatrixRow r = row(kCheckInit, ins);
        if (arm_) {
          auto home = arm_->inverse(kinematics::tool_down(options_.home), home_seed());
          if (!home) {
            error(ins, "INIT: the home position " + kinematics::format_point(options_.home) +
                           " is out of reach: " + home.message());
            return;
          }
          r.joints = *home;
          current_ = *home;
        }
        add(std::move(r));
        return;
      }
      case K::Begin:
        add(row(kCheckBegin, ins));
        return;
      case K::End:
        add(row(kCheckEnd, ins));
        return;
      case K::Pause:
        add(row(kCheckPause, ins));
        return;
      case K::Timer: {
        MatrixRow r = row(kCheckTimer, ins);
        r.duration = ins.seconds;
        add(std::move(r));
        return;
      }
      case K::Hand: {
        MatrixRow r = row(kCheckHand, ins);
        r.value = ins.close ? 1.0 : 0.0;
        r.duration = options_.hand_time;
        add(std::move(r));
        return;
      }
      case K::MoveJ: {
        if (!need_arm(ins)) return;
        if (ins.joints.size() != limits_.size()) {
          error(ins, "MOVEJ: the arm has " + std::to_string(limits_.size()) + " joints",
                ins.column);
          return;
        }
        for (std::size_t i = 0; i < limits_.size(); ++i) {
          if (ins.joints[i] < limits_[i].lower || ins.joints[i] > limits_[i].upper) {
            char buf[160];
            std::snprintf(
                buf, sizeof buf,
                "MOVEJ: joint %zu (%s) at %.1f degrees is beyond its limits (%.1f to %.1f)", i + 1,
                limits_[i].name.c_str(), ins.joints[i] * 180 / M_PI, limits_[i].lower * 180 / M_PI,
                limits_[i].upper * 180 / M_PI);
            error(ins, buf, ins.column);
            return;
          }
        }
        joint_move(ins, ins.joints);
        return;
      }
      case K::MoveP: {
        if (!need_arm(ins)) return;
        auto q = arm_->inverse(kinematics::tool_down(ins.point, ins.yaw), *current_);
        if (!q) {
          error(ins, "MOVEP: " + q.message(), ins.column);
          return;
        }
        joint_move(ins, *q);
        return;
      }
      case K::MoveL:
        if (!need_arm(ins)) return;
        line_move(ins);
        return;
    }
  }

  std::vector<double> home_seed() const {
    if (options_.home_seed.size() == limits_.size()) return options_.home_seed;
    std::vector<double> mid;
    for (const auto& l : limits_) mid.push_back(0.5 * (l.lower + l.upper));
    return mid;
  }

  // MOVEJ / MOVEP: joint interpolation on one synchronised trapezoid.
  void joint_move(const Instruction& ins, const std::vector<double>& target) {
    const double scale = ins.speed.value_or(options_.joint_speed) / 100.0;
    const std::vector<double> start = *current_;
    std::vector<double> d(start.size()), v(start.size()), a(start.size());
    for (std::size_t i = 0; i < start.size(); ++i) {
      d[i] = std::abs(target[i] - start[i]);
      v[i] = limits_[i].velocity * scale;
      a[i] = limits_[i].acceleration * scale;
    }
    const Profile p = synchronised(d, v, a);
    const int n = std::max(1, static_cast<int>(std::ceil(p.T / options_.row_time - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      MatrixRow r = row(kCheckMove, ins);
      const double s = k == n ? 1.0 : p.at(p.T * k / n);
      r.joints.resize(start.size());
      for (std::size_t i = 0; i < start.size(); ++i)
        r.joints[i] = start[i] + s * (target[i] - start[i]);
      if (k == n) r.joints = target;
      r.duration = p.T / n;
      if (!add(std::move(r))) return;
    }
    current_ = target;
  }

  // MOVEL: the tool on the straight line, sampled in time and solved row by row.
  void line_move(const Instruction& ins) {
    const Eigen::Isometry3d from = arm_->forward(*current_);
    const Eigen::Isometry3d to = kinematics::tool_down(ins.point, ins.yaw);
    const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
    const double length = (to.translation() - from.translation()).norm();
    const double turn = qa.angularDistance(qb);
    double speed = ins.speed.value_or(options_.linear_speed);
    double slower = 1.0;  // time stretch that keeps the joints' accelerations in their limits
    for (int attempt = 0; attempt < 6; ++attempt) {
      const Profile p = synchronised(
          {length, turn}, {speed, options_.angular_speed * speed / options_.linear_speed},
          {options_.linear_acceleration / (slower * slower),
           options_.angular_acceleration / (slower * slower)});
      int n = static_cast<int>(std::ceil(p.T / options_.row_time - 1e-9));
      n = std::max({n, 1, static_cast<int>(std::ceil(length / options_.line_step - 1e-9)),
                    static_cast<int>(std::ceil(turn / 0.05 - 1e-9))});
      if (static_cast<std::size_t>(n) > options_.max_rows)
        n = static_cast<int>(options_.max_rows) + 1;
      const double dt = p.T > 0 ? p.T / n : 0.0;
      std::vector<MatrixRow> rows;
      rows.reserve(n);
      std::vector<double> previous = *current_;
      double worst = 0.0;               // largest joint speed / its limit
      double worst_acceleration = 0.0;  // largest joint acceleration / its limit
      std::vector<double> velocity(limits_.size(), 0.0);
      for (int k = 1; k <= n; ++k) {
        const double s = k == n ? 1.0 : p.at(p.T * k / n);
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = qa.slerp(s, qb).toRotationMatrix();
        pose.translation() = from.translation() + s * (to.translation() - from.translation());
        if (k == n) pose = to;
        auto q = arm_->inverse(pose, previous);
        if (!q) {
          error(ins,
                "MOVEL: the line to " + kinematics::format_point(ins.point) +
                    " leaves the reach of the arm: " + q.message(),
                ins.column);
          return;
        }
        for (std::size_t i = 0; i < q->size(); ++i) {
          const double jump = std::abs((*q)[i] - previous[i]);
          if (jump > kMaxRowJump) {
            error(ins,
                  "MOVEL: on the line to " + kinematics::format_point(ins.point) + ", near " +
                      kinematics::format_point(pose.translation()) + ", joint " +
                      std::to_string(i + 1) +
                      " would have to turn abruptly (a singularity or joint limit); use MOVEP",
                  ins.column);
            return;
          }
          if (dt > 0) {
            worst = std::max(worst, jump / (dt * limits_[i].velocity));
            // The rows blend: speed changes from row to row (from rest at the first,
            // to rest after the last), as the safety check counts it.
            const double v = ((*q)[i] - previous[i]) / dt;
            const double change =
                k == 1 ? std::abs(v) / (0.5 * dt) : std::abs(v - velocity[i]) / dt;
            const double stop = k == n ? std::abs(v) / (0.5 * dt) : 0.0;
            worst_acceleration =
                std::max(worst_acceleration, std::max(change, stop) / limits_[i].acceleration);
            velocity[i] = v;
          }
        }
        MatrixRow r = row(kCheckMove, ins);
        r.joints = *q;
        r.duration = dt;
        previous = std::move(*q);
        rows.push_back(std::move(r));
      }
      if ((worst <= 1.0 + 1e-9 && worst_acceleration <= 1.0 + 1e-9) || attempt == 5) {
        if (worst > 1.0 + 1e-9) {
          for (auto& r : rows) r.duration *= worst;  // last resort: slower rows
        }
        for (auto& r : rows) {
          if (!add(std::move(r))) return;
        }
        current_ = previous;
        return;
      }
      // A joint would be too fast or accelerate too hard: slow the whole line down.
      const double stretch = std::max({1.0, worst, std::sqrt(worst_acceleration)}) * 1.05;
      speed /= stretch;
      if (worst_acceleration > 1.0 + 1e-9) slower *= stretch;
    }
  }

  const Kinematics* arm_;
  CompileOptions options_;
  std::string file_;
  std::vector<JointLimit> limits_;
  std::optional<std::vector<double>> current_;
  ExecutionMatrix matrix_;
  std::vector<Diagnostic> errors_;
  bool stopped_ = false;
};

}  // namespace

Result<ExecutionMatrix> compile_program(const std::vector<Instruction>& program,
                                        const Kinematics* arm, const CompileOptions& options,
                                        const std::string& file) {
  return Compiler(arm, options, file).run(program);
}

Result<ExecutionMatrix> compile_source(std::string_view source, const std::string& file,
                                       const Kinematics* arm, const CompileOptions& options) {
  ParseLimits limits;
  if (arm) limits.joint_count = arm->joints().size();
  ParsedProgram parsed = parse_program(source, file, limits);
  if (!parsed.diagnostics.empty()) {
    return make_error(join(parsed.diagnostics));
  }
  return compile_program(parsed.instructions, arm, options, file);
}

}  // namespace sortcell::robot_language
