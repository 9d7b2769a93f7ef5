// The generic and the JointBus contract on the real simulator plugin.
#include "sortcell/conformance/joint_bus_contract.hpp"
#include "sortcell/conformance/plugin_contract.hpp"

namespace {
const char* kJoints =
    "joints: [{name: j1, lower: -3, upper: 3, velocity: 1.5, acceleration: 3},"
    " {name: j2, lower: -2, upper: 2, velocity: 1.0, acceleration: 2},"
    " {name: j3, lower: -3, upper: 3, velocity: 2.0, acceleration: 4}]";

struct SimulatorTraits {
  using Interface = sortcell::JointBus;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() { return bus_params(); }
  static std::vector<std::string> invalid_params() {
    return {"{speed_scale: 0}",
            std::string("{") + kJoints + ", initial: [0, 0]}",
            std::string("{") + kJoints + ", faults: [{kind: error, joint: j9}]}",
            "{joints: [{name: j1, lower: 1, upper: -1}]}",
            "{}"};  // no arm model and no joints
  }
  static bool exercise(sortcell::JointBus& bus, sortcell::conformance::TestEnvironment&) {
    return bus.state().ok();
  }
  static std::string bus_params() { return std::string("{") + kJoints + "}"; }
  static std::string faulty_params() {
    return std::string("{") + kJoints + ", faults: [{kind: error, joint: j2, at_command: 2}]}";
  }
  static std::vector<double> target() { return {0.8, -0.5, 1.2}; }
  static double tolerance() { return 1e-6; }
};
}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, SimulatorTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_joint_bus_contract, SimulatorTraits);
