// Timing, limits, each injected fault and the emergency stop of the simulator.
#include <doctest/doctest.h>

#include "sortcell/bus/blended_motion.hpp"
#include "sortcell/bus/emergency.hpp"
#include "sortcell/conformance/environment.hpp"
#include "sortcell/joint_bus.hpp"

using namespace sortcell;
using namespace sortcell::conformance;

namespace {
const std::string kJoints =
    "joints: [{name: a, lower: -3, upper: 3, velocity: 1.0, acceleration: 2.0},"
    " {name: b, lower: -1, upper: 1, velocity: 0.5, acceleration: 1.0}]";

std::shared_ptr<JointBus> bus_with(TestEnvironment& env, const std::string& extra = "") {
  static auto lib = open_library(SORTCELL_TEST_PLUGIN);
  auto bus =
      configured<JointBus>(*lib, env, "{" + kJoints + (extra.empty() ? "" : ", " + extra) + "}");
  REQUIRE(bus->enable().ok());
  return bus;
}
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST_CASE("simulator: trapezoidal timing follows the slowest joint's limits") {
  TestEnvironment env;
  auto bus = bus_with(env);
  // Joint a: 2 rad at 1 rad/s, 2 rad/s^2 -> 0.5 s ramps: 2/1 + 1/2 = 2.5 s.
  // Joint b: 0.2 rad at 0.5, 1.0 -> triangular? 0.2 <= 0.25 -> 2*sqrt(0.2) = 0.894 s.
  REQUIRE(bus->move({2.0, 0.2}, 0.0).ok());
  CHECK(env.clock().now() == doctest::Approx(2.5).epsilon(1e-6));
  // A longer requested duration wins.
  REQUIRE(bus->move({2.0, 0.0}, 4.0).ok());
  CHECK(env.clock().now() == doctest::Approx(6.5).epsilon(1e-6));
  auto s = bus->state();
  CHECK(s->positions[0] == doctest::Approx(2.0));
  CHECK(s->positions[1] == doctest::Approx(0.0));
}

TEST_CASE("simulator: speed_scale slows moves, realtime steps give the same result") {
  TestEnvironment env;
  auto bus = bus_with(env, "speed_scale: 0.5, realtime: true, step: 0.01");
  REQUIRE(bus->move({1.0, 0.0}, 0.0).ok());
  // a: 1 rad at 0.5 rad/s, 1 rad/s^2: 1/0.5 + 0.5/1 = 2.5 s.
  CHECK(env.clock().now() == doctest::Approx(2.5).epsilon(1e-3));
  CHECK(bus->state()->positions[0] == doctest::Approx(1.0));
}

TEST_CASE("simulator: targets outside the limits are refused and nothing moves") {
  TestEnvironment env;
  auto bus = bus_with(env);
  auto r = bus->move({0.0, 1.5}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "'b'"));
  CHECK(contains(r.message(), "outside its limits"));
  CHECK(env.clock().now() == 0.0);
  CHECK(bus->state()->faults.empty());
  CHECK_FALSE(bus->move({0.0, std::nan("")}, 0.0).ok());
}

TEST_CASE("simulator: a joint reporting an error stops every joint mid-move") {
  TestEnvironment env;
  auto bus = bus_with(env, "faults: [{kind: error, joint: b, at_command: 1, code: 0x2310}]");
  auto r = bus->move({2.0, 0.2}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "'b'"));
  CHECK(contains(r.message(), "2310"));
  auto s = bus->state();
  REQUIRE(s->faults.size() == 1);
  CHECK(s->faults[0].joint == "b");
  CHECK(s->faults[0].time == doctest::Approx(1.25));  // half way through the 2.5 s move
  CHECK(s->positions[0] > 0.1);
  CHECK(s->positions[0] < 1.9);
  CHECK_FALSE(s->enabled);
  CHECK_FALSE(bus->gripper(true).ok());
  REQUIRE(bus->reset().ok());
  CHECK(bus->move({2.0, 0.2}, 0.0).ok());
}

TEST_CASE("simulator: a silent joint is noticed after the response timeout") {
  TestEnvironment env;
  auto bus =
      bus_with(env, "response_timeout: 0.2, faults: [{kind: silent, joint: a, at_time: 1.0}]");
  auto r = bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "stopped responding"));
  auto s = bus->state();
  CHECK(s->faults[0].time == doctest::Approx(1.2));
  // Joint a froze at t = 1.0: 0.25 (ramp) + 0.5 (cruise) = 0.75 rad.
  CHECK(s->positions[0] == doctest::Approx(0.75));
}

TEST_CASE("simulator: a lost command and a following error are detected") {
  TestEnvironment env;
  auto bus =
      bus_with(env,
               "following_window: 0.05, faults: [{kind: lost_command, joint: b, at_command: 1},"
               " {kind: following_error, joint: a, at_command: 2}]");
  auto lost = bus->move({0.0, 0.5}, 0.0);
  REQUIRE_FALSE(lost.ok());
  CHECK(contains(lost.message(), "command lost"));
  CHECK(bus->state()->positions[1] == 0.0);  // never started
  REQUIRE(bus->reset().ok());
  const double t0 = env.clock().now();
  auto lag = bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(lag.ok());
  CHECK(contains(lag.message(), "following error"));
  auto s = bus->state();
  // a froze half way (1.25 s, 1.0 rad); the command ran on by the window before the stop.
  CHECK(s->positions[0] == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(s->faults.back().time - t0 == doctest::Approx(1.30).epsilon(0.01));
}

TEST_CASE("simulator: bus error and the emergency stop command stop the bus") {
  TestEnvironment env;
  auto bus = bus_with(env, "faults: [{kind: bus_error, at_command: 2}]");
  REQUIRE(bus->move({0.5, 0.0}, 0.0).ok());
  auto r = bus->move({0.0, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "bus error"));
  CHECK(bus->state()->faults[0].joint.empty());
  REQUIRE(bus->reset().ok());

  auto* estop = dynamic_cast<bus::EmergencyStop*>(bus.get());
  REQUIRE(estop != nullptr);
  estop->emergency_stop("light curtain");
  auto s = bus->state();
  REQUIRE(s->faults.size() == 1);
  CHECK(contains(s->faults[0].reason, "light curtain"));
  auto refused = bus->move({0.5, 0.0}, 0.0);
  REQUIRE_FALSE(refused.ok());
  CHECK(contains(refused.message(), "emergency stop"));
  REQUIRE(bus->reset().ok());
  CHECK(bus->move({0.5, 0.0}, 0.0).ok());
}

TEST_CASE("simulator: the session's stop flag interrupts a realtime move") {
  TestEnvironment env;
  auto bus = bus_with(env, "realtime: true");
  // The stop flag the kernel owns is set: the move halts at once and disables the bus.
  auto* flag = const_cast<std::atomic<bool>*>(env.context().stop_requested);
  flag->store(true);
  auto r = bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "stopped"));
  CHECK(bus->state()->positions[0] == 0.0);
  flag->store(false);
}

TEST_CASE("simulator: pass() goes through a target at constant speed, within the limits") {
  TestEnvironment env;
  auto bus = bus_with(env);
  auto* blended = dynamic_cast<bus::BlendedMotion*>(bus.get());
  REQUIRE(blended);
  // 0.2 rad in 0.4 s: constant 0.5 rad/s, and still moving at the end.
  REQUIRE(blended->pass({0.2, 0.0}, 0.4).ok());
  CHECK(env.clock().now() == doctest::Approx(0.4));
  auto s = bus->state();
  CHECK(s->positions[0] == doctest::Approx(0.2));
  CHECK(s->velocities[0] == doctest::Approx(0.5));
  // Too fast for joint b (0.5 rad/s): the row is stretched to its velocity limit.
  REQUIRE(blended->pass({0.2, 0.5}, 0.1).ok());
  CHECK(env.clock().now() == doctest::Approx(0.4 + 1.0));
  CHECK(bus->state()->velocities[1] == doctest::Approx(0.5));
  // The last row of a motion is a move: it ends at rest.
  REQUIRE(bus->move({0.3, 0.5}, 0.2).ok());
  CHECK(bus->state()->velocities[0] == 0.0);
  // Refused like move(): outside the limits, and after a stop until enabled again.
  auto outside = blended->pass({0.3, 1.5}, 0.1);
  REQUIRE_FALSE(outside.ok());
  CHECK(contains(outside.message(), "outside its limits"));
  REQUIRE(bus->stop().ok());
  CHECK_FALSE(blended->pass({0.0, 0.0}, 1.0).ok());
  REQUIRE(bus->enable().ok());
  CHECK(blended->pass({0.0, 0.0}, 1.0).ok());
}
