#include <doctest/doctest.h>

#include "sortcell/kernel/faults.hpp"

using sortcell::kernel::ArmedFaults;

TEST_CASE("a fault point fires once, on the N-th time it is reached") {
  auto points = ArmedFaults::parse("session.after_pick=3,bus.move");
  REQUIRE(points.ok());
  ArmedFaults faults(*points);
  CHECK(faults.fire("bus.move"));
  CHECK_FALSE(faults.fire("bus.move"));
  CHECK_FALSE(faults.fire("session.after_pick"));
  CHECK_FALSE(faults.fire("session.after_pick"));
  CHECK(faults.fire("session.after_pick"));
  CHECK_FALSE(faults.fire("session.after_pick"));
  CHECK_FALSE(faults.fire("never.armed"));
}

TEST_CASE("a malformed fault spec is refused") {
  CHECK_FALSE(ArmedFaults::parse("a=x").ok());
  CHECK_FALSE(ArmedFaults::parse("a=0").ok());
}
