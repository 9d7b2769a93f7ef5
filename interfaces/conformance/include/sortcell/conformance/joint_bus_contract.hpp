// The behavioural contract of a JointBus. Use it beside plugin_contract.hpp:
//
//   struct Traits {
//     using Interface = sortcell::JointBus;
//     static std::string library();                   // the plugin file
//     static std::string bus_params();                // YAML: a healthy bus with a gripper
//     static std::string faulty_params();             // YAML: the same bus with one fault
//                                                     // armed during its second move
//     static std::vector<double> target();            // a reachable joint target
//     static double tolerance() { return 1e-3; }      // rad, reached vs commanded
//     // Optional: static void prepare(TestEnvironment& env) sets up services (and may
//     // inject a transport) before each configure.
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_joint_bus_contract, Traits);
//
// Everything runs on the environment's simulated clock: a move must take time on it.
#pragma once

#include <cmath>
#include <vector>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/joint_bus.hpp"

namespace sortcell::conformance {

inline bool reached(const std::vector<double>& have, const std::vector<double>& want, double tol) {
  if (have.size() != want.size()) return false;
  for (std::size_t i = 0; i < have.size(); ++i)
    if (!(std::abs(have[i] - want[i]) <= tol)) return false;
  return true;
}

}  // namespace sortcell::conformance

TEST_CASE_TEMPLATE_DEFINE("joint bus contract", Traits, sortcell_joint_bus_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(Traits::library());
  TestEnvironment env;
  prepare<Traits>(env);
  const std::vector<double> target = Traits::target();

  SUBCASE("enable, move to a target within tolerance, report the state; the move takes time") {
    auto bus = configured<JointBus>(*lib, env, Traits::bus_params());
    REQUIRE(bus->enable().ok());
    auto before = bus->state();
    REQUIRE(before.ok());
    REQUIRE(before->positions.size() == target.size());
    CHECK(before->enabled);
    CHECK(before->faults.empty());
    const double t0 = env.clock().now();
    auto moved = bus->move(target, 0.0);
    REQUIRE_MESSAGE(moved.ok(), (moved.ok() ? "" : moved.message()));
    CHECK(env.clock().now() > t0);
    auto after = bus->state();
    REQUIRE(after.ok());
    CHECK_MESSAGE(reached(after->positions, target, Traits::tolerance()), "the bus did not reach the target");
    CHECK_FALSE(after->moving);
    CHECK(after->faults.empty());
    // Back to the start, taking at least the requested duration.
    const double t1 = env.clock().now();
    REQUIRE(bus->move(before->positions, 3.0).ok());
    CHECK(env.clock().now() - t1 >= 3.0 - 0.02);
    CHECK(reached(bus->state()->positions, before->positions, Traits::tolerance()));
    bus->shutdown();
  }

  SUBCASE("a move before enable and a move of the wrong size are refused with a message") {
    auto bus = configured<JointBus>(*lib, env, Traits::bus_params());
    auto early = bus->move(target, 0.0);
    CHECK_FALSE(early.ok());
    if (!early.ok()) CHECK_FALSE(early.message().empty());
    REQUIRE(bus->enable().ok());
    std::vector<double> wrong = target;
    wrong.push_back(0.0);
    CHECK_FALSE(bus->move(wrong, 0.0).ok());
    CHECK_FALSE(bus->move({}, 0.0).ok());
    bus->shutdown();
  }

  SUBCASE("the gripper closes and opens, and the state says so") {
    auto bus = configured<JointBus>(*lib, env, Traits::bus_params());
    REQUIRE(bus->enable().ok());
    REQUIRE(bus->gripper(true).ok());
    CHECK(bus->state()->gripper_closed);
    REQUIRE(bus->gripper(false).ok());
    CHECK_FALSE(bus->state()->gripper_closed);
    bus->shutdown();
  }

  SUBCASE("stop halts the bus; nothing moves until it is enabled again") {
    auto bus = configured<JointBus>(*lib, env, Traits::bus_params());
    REQUIRE(bus->enable().ok());
    REQUIRE(bus->stop().ok());
    auto s = bus->state();
    REQUIRE(s.ok());
    CHECK_FALSE(s->moving);
    const auto where = s->positions;
    CHECK_FALSE(bus->move(target, 0.0).ok());
    CHECK(reached(bus->state()->positions, where, Traits::tolerance()));
    REQUIRE(bus->enable().ok());
    CHECK(bus->move(target, 0.0).ok());
    bus->shutdown();
  }

  SUBCASE("an injected fault stops the bus, is reported, refuses motion until reset") {
    auto bus = configured<JointBus>(*lib, env, Traits::faulty_params());
    REQUIRE(bus->enable().ok());
    auto start = bus->state();
    REQUIRE(start.ok());
    REQUIRE_MESSAGE(bus->move(target, 0.0).ok(), "the first move must succeed");
    auto faulted = bus->move(start->positions, 0.0);
    REQUIRE_FALSE(faulted.ok());
    CHECK_FALSE(faulted.message().empty());
    auto s = bus->state();
    REQUIRE(s.ok());
    REQUIRE_FALSE(s->faults.empty());
    CHECK_FALSE(s->faults.front().reason.empty());
    CHECK(s->faults.front().time > 0.0);
    CHECK_FALSE(s->moving);
    // Nothing keeps moving after the fault.
    const auto stopped_at = s->positions;
    env.clock().advance(1.0);
    CHECK(reached(bus->state()->positions, stopped_at, 1e-9));
    CHECK_FALSE(bus->move(target, 0.0).ok());
    CHECK_FALSE(bus->enable().ok());
    // Recovery.
    auto reset = bus->reset();
    REQUIRE_MESSAGE(reset.ok(), (reset.ok() ? "" : reset.message()));
    CHECK(bus->state()->faults.empty());
    auto again = bus->move(start->positions, 0.0);
    REQUIRE_MESSAGE(again.ok(), (again.ok() ? "" : again.message()));
    CHECK(reached(bus->state()->positions, start->positions, Traits::tolerance()));
    bus->shutdown();
  }
}
