#include "sortcell/program/executor.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <string>

#include "sortcell/bus/blended_motion.hpp"

namespace sortcell::program {
namespace {

// The active faults of the bus in words, for an error that stopped a row.
std::string faults_of(JointBus& bus) {
  auto state = bus.state();
  if (!state || state->faults.empty()) return "";
  std::string s = " [faults:";
  for (const auto& f : state->faults)
    s += " " + (f.joint.empty() ? "bus" : f.joint) + ": " + f.reason + ";";
  s.back() = ']';
  return s;
}

bool stopping(const std::atomic<bool>* stop) { return stop && stop->load(); }

}  // namespace

const char* check_code_name(int code) {
  switch (code) {
    case kCheckInit:
      return "INIT";
    case kCheckBegin:
      return "BEGIN";
    case kCheckEnd:
      return "END";
    case kCheckMove:
      return "MOVE";
    case kCheckHand:
      return "HAND";
    case kCheckTimer:
      return "TIMER";
    case kCheckPause:
      return "PAUSE";
    default:
      return nullptr;
  }
}

Status validate(const ExecutionMatrix& matrix, std::size_t joint_count) {
  for (std::size_t i = 0; i < matrix.rows.size(); ++i) {
    const MatrixRow& row = matrix.rows[i];
    if (!check_code_name(row.check_code)) {
      return make_error(row_name(i, row) + ": undefined check code " +
                        std::to_string(row.check_code) + "; nothing was run");
    }
    if (!std::isfinite(row.duration) || row.duration < 0) {
      return make_error(row_name(i, row) +
                        ": the duration is not a finite number >= 0; nothing was run");
    }
    const bool needs_joints = row.check_code == kCheckMove;
    if ((needs_joints || !row.joints.empty()) && row.joints.size() != joint_count) {
      return make_error(row_name(i, row) + ": " + std::to_string(row.joints.size()) +
                        " joint values for an arm of " + std::to_string(joint_count) +
                        " joints; nothing was run");
    }
    for (double q : row.joints) {
      if (!std::isfinite(q))
        return make_error(row_name(i, row) + ": a joint value is not a number; nothing was run");
    }
  }
  return {};
}

Status Executor::run(const ExecutionMatrix& matrix, JointBus& bus, Clock& clock,
                     const std::atomic<bool>* stop, std::function<void(const MatrixRow&)> on_row) {
  rows_done_ = 0;
  auto state = bus.state();
  if (!state) return state.error();
  std::size_t joints = state->positions.size();
  if (joints == 0) {
    for (const auto& row : matrix.rows) {
      if (!row.joints.empty()) {
        joints = row.joints.size();
        break;
      }
    }
  }
  if (auto valid = validate(matrix, joints); !valid) return valid;
  if (options_.arm && options_.cell) {
    const auto violations = check_motion(matrix, *options_.arm, *options_.cell, options_.limits);
    if (!violations.empty()) {
      std::string why = "motion refused, nothing was run:";
      for (const auto& v : violations) why += "\n  " + v.message;
      return make_error(why);
    }
  }
  auto* blending = dynamic_cast<bus::BlendedMotion*>(&bus);

  for (std::size_t i = 0; i < matrix.rows.size(); ++i) {
    const MatrixRow& row = matrix.rows[i];
    if (stopping(stop)) {
      (void)bus.stop();
      return make_error("stopped on request before " + row_name(i, row) + "; the arm is halted");
    }
    Status done;
    switch (row.check_code) {
      case kCheckInit:
        done = bus.enable();
        if (done && !row.joints.empty()) done = bus.move(row.joints, 0.0);
        break;
      case kCheckBegin:
      case kCheckEnd:
        break;
      case kCheckMove:
        done = blending && blends_into_next(matrix, i) ? blending->pass(row.joints, row.duration)
                                                       : bus.move(row.joints, row.duration);
        break;
      case kCheckHand:
        done = bus.gripper(row.value > 0.5);
        break;
      case kCheckTimer: {
        // In slices, so a stop request is not kept waiting for a long timer.
        const double slice = options_.timer_slice > 0 ? options_.timer_slice : row.duration;
        for (double left = row.duration; left > 0 && !stopping(stop); left -= slice) {
          clock.sleep_for(std::min(left, slice));
        }
        break;
      }
      case kCheckPause:
        if (options_.on_pause) done = options_.on_pause(row);
        break;
      default:  // validate() let no other code through; kept for safety
        return make_error(row_name(i, row) + ": undefined check code " +
                          std::to_string(row.check_code));
    }
    if (!done) {
      const std::string faults = faults_of(bus);
      (void)bus.stop();
      if (stopping(stop) && faults.empty())
        return make_error("stopped on request during " + row_name(i, row) + "; the arm is halted");
      return make_error(row_name(i, row) + ": " + done.message() + faults);
    }
    ++rows_done_;
    if (on_row) on_row(row);
  }
  return {};
}

namespace {

// Tells the log what the arm would do, and keeps the state it would reach.
class DryRunBus final : public JointBus {
 public:
  static ParamSpecs parameters() { return {}; }
  explicit DryRunBus(std::size_t joints) {
    state_.positions.assign(joints, 0.0), state_.velocities.assign(joints, 0.0);
  }

 protected:
  Status on_configure(const Context&, const Params&) override { return {}; }
  Status do_enable() override {
    state_.enabled = true;
    log().info("dry run: enable");
    return {};
  }
  Status do_move(const std::vector<double>& target, double duration) override {
    if (!state_.enabled) return make_error("the drives are not enabled");
    if (target.size() != state_.positions.size()) {
      return make_error(std::to_string(target.size()) + " joint values for " +
                        std::to_string(state_.positions.size()) + " joints");
    }
    log().info("dry run: move to [{:.4f}] in {:.3f} s", fmt::join(target, ", "), duration);
    state_.positions = target;
    if (context().clock) context().clock->sleep_for(duration);
    return {};
  }
  Status do_gripper(bool close) override {
    log().info("dry run: gripper {}", close ? "close" : "open");
    state_.gripper_closed = close;
    return {};
  }
  Result<JointState> do_state() override { return state_; }
  Status do_stop() override {
    log().info("dry run: quick stop");
    return {};
  }
  Status do_reset() override { return {}; }

 private:
  JointState state_;
};

}  // namespace

std::unique_ptr<JointBus> make_dry_run_bus(std::size_t joint_count) {
  return std::make_unique<DryRunBus>(joint_count);
}

}  // namespace sortcell::program
