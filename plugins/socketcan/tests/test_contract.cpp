// The generic and the JointBus contract on the socketcan plugin, run against
// simulated CiA 402 drives over a socketpair (these machines have no AF_CAN).
#include "sortcell/conformance/joint_bus_contract.hpp"
#include "sortcell/conformance/plugin_contract.hpp"

namespace {
const std::string kBus =
    "transport: socketpair, gripper: {node_id: 1, output_bit: 16, time: 0.2}, joints: ["
    "{name: j1, node_id: 1, counts_per_radian: 10000, lower: -3, upper: 3, velocity: 1.5, acceleration: 3},"
    " {name: j2, node_id: 2, counts_per_radian: 20000, direction: -1, lower: -2, upper: 2, velocity: 1.0, acceleration: 2},"
    " {name: j3, node_id: 3, counts_per_radian: 10000, offset: 0.1, lower: -3, upper: 3, velocity: 2.0, acceleration: 4}]";

struct SocketCanTraits {
  using Interface = sortcell::JointBus;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() { return bus_params(); }
  static std::vector<std::string> invalid_params() {
    return {"{transport: socketpair}",                                          // no joints
            "{transport: socketpair, joints: [{name: a, node_id: 200, lower: 0, upper: 1}]}",
            "{transport: socketpair, joints: [{name: a, node_id: 1}]}",          // no limits
            "{" + kBus + ", estop_frame: '12#00'}",
            "{" + kBus + ", faults: [{kind: silent, joint: nope}]}",
            "{transport: injected, interface: nothing-provided, joints: [{name: a, node_id: 1, lower: 0, upper: 1}]}",
            "{transport: socketcan, interface: scnone0, joints: [{name: a, node_id: 1, lower: 0, upper: 1}]}"};
  }
  static bool exercise(sortcell::JointBus& bus, sortcell::conformance::TestEnvironment&) {
    return bus.state().ok();
  }
  static std::string bus_params() { return "{" + kBus + "}"; }
  static std::string faulty_params() {
    return "{" + kBus + ", faults: [{kind: error, joint: j2, at_command: 2, code: 0x2310}]}";
  }
  static std::vector<double> target() { return {0.8, -0.5, 1.2}; }
  static double tolerance() { return 2e-3; }
};
}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, SocketCanTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_joint_bus_contract, SocketCanTraits);
