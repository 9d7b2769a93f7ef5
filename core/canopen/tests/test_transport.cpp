#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "sortcell/canopen/transport.hpp"

using namespace sortcell;
using namespace sortcell::canopen;

TEST_CASE("a socketpair carries 16-byte frames both ways and times out on the clock") {
  SimulatedClock clock;
  auto pair = make_socketpair(clock);
  REQUIRE(pair.ok());
  const Frame f = make_frame(0x123, {1, 2, 3});
  REQUIRE(pair->a->send(f).ok());
  auto got = pair->b->receive(0.1);
  REQUIRE(got.ok());
  REQUIRE(got->has_value());
  CHECK(**got == f);
  const double t0 = clock.now();
  auto none = pair->a->receive(0.25);
  REQUIRE(none.ok());
  CHECK_FALSE(none->has_value());
  CHECK(clock.now() - t0 == doctest::Approx(0.25).epsilon(0.01));
}

TEST_CASE("the idle handler runs while a receiver waits") {
  SimulatedClock clock;
  auto pair = make_socketpair(clock);
  REQUIRE(pair.ok());
  int calls = 0;
  auto* b = pair->b.get();
  pair->a->set_idle([&](double) {
    clock.sleep_for(0.01);
    if (++calls == 3) (void)b->send(make_frame(0x701, {0x05}));
  });
  auto got = pair->a->receive(1.0);
  REQUIRE(got.ok());
  REQUIRE(got->has_value());
  CHECK(calls == 3);
  CHECK(clock.now() == doctest::Approx(0.03));
}

TEST_CASE("SocketCAN says plainly when the interface or the address family is missing") {
  auto t = open_socketcan("scnone0");
  if (t.ok()) {
    MESSAGE("this machine has an interface named scnone0?");
    return;
  }
  const std::string& m = t.message();
  MESSAGE(m);
  const bool no_family = m.find("no SocketCAN") != std::string::npos;
  const bool no_iface = m.find("not found") != std::string::npos;
  CHECK((no_family || no_iface));
  CHECK(m.find("scnone0") != std::string::npos);
  CHECK_FALSE(open_socketcan("").ok());
}

TEST_CASE("the candump logger writes every frame in candump -l form") {
  SimulatedClock clock;
  clock.advance(1.5);
  auto pair = make_socketpair(clock);
  REQUIRE(pair.ok());
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sortcell-candump-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "bus.log";
  std::filesystem::remove(path);
  auto peer = std::move(pair->b);
  {
    auto log = CandumpLogger::open(std::move(pair->a), path, clock, 1000.0);
    REQUIRE(log.ok());
    REQUIRE((*log)->send(make_frame(0x601, {0x40, 0x41, 0x60, 0, 0, 0, 0, 0})).ok());
    REQUIRE(peer->send(make_frame(0x581, {0x4B, 0x41, 0x60, 0, 0x37, 0x02, 0, 0})).ok());
    auto got = (*log)->receive(0.1);
    REQUIRE(got.ok());
    REQUIRE(got->has_value());
  }
  std::ifstream in(path);
  std::string l1, l2;
  std::getline(in, l1);
  std::getline(in, l2);
  CHECK(l1 == "(1001.500000) socketpair 601#4041600000000000");
  auto parsed = parse_candump_line(l2);
  REQUIRE(parsed.ok());
  CHECK(parsed->frame == make_frame(0x581, {0x4B, 0x41, 0x60, 0, 0x37, 0x02, 0, 0}));
  CHECK(parsed->time == doctest::Approx(1001.5));
  CHECK_FALSE(parse_candump_line("garbage").ok());
  std::filesystem::remove_all(dir);
}
