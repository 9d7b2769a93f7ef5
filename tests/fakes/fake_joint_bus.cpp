// A JointBus whose joints jump to their targets, advancing the clock by the duration.
#include "fake.hpp"
#include "sortcell/joint_bus.hpp"

namespace sortcell::fakes {

class FakeJointBus final : public JointBus {
 public:
  static ParamSpecs parameters() {
    auto p = failure_params();
    p.push_back(param_int("joints", 6, 1, 16, "number of joints"));
    return p;
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    state_.positions.assign(static_cast<std::size_t>(p.get_int("joints")), 0.0);
    state_.velocities.assign(state_.positions.size(), 0.0);
    return failures_.check("configure");
  }
  Status do_enable() override {
    if (auto s = failures_.check("enable"); !s) return s;
    state_.enabled = true;
    return {};
  }
  Status do_move(const std::vector<double>& target, double duration) override {
    if (auto s = failures_.check("move"); !s) {
      state_.faults.push_back({"", s.message(), context().clock->now()});
      return s;
    }
    if (!state_.enabled) return make_error("bus not enabled");
    if (!state_.faults.empty()) return make_error("motion refused: bus has a fault; reset first");
    if (target.size() != state_.positions.size())
      return make_error("expected " + std::to_string(state_.positions.size()) + " joint values");
    context().clock->sleep_for(duration);
    state_.positions = target;
    return {};
  }
  Status do_gripper(bool close) override {
    if (auto s = failures_.check("gripper"); !s) return s;
    state_.gripper_closed = close;
    return {};
  }
  Result<JointState> do_state() override { return state_; }
  Status do_stop() override { return {}; }
  Status do_reset() override {
    state_.faults.clear();
    state_.enabled = true;
    return {};
  }

 private:
  Failures failures_;
  JointState state_;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeJointBus, sortcell::JointBus, "fake_joint_bus", "1.0.0",
                "test double: joints jump to targets; fail_on/throw_on for error paths");
