// The socketcan bus against simulated CiA 402 drives through an injected
// transport: the start-up sequence, a profile position move, each fault,
// a drive that never answers, malformed and unexpected frames, the candump log.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <random>

#include "sortcell/bus/emergency.hpp"
#include "sortcell/canopen/simulated_drive.hpp"
#include "sortcell/canopen/transport_registry.hpp"
#include "sortcell/conformance/environment.hpp"
#include "sortcell/joint_bus.hpp"

using namespace sortcell;
using namespace sortcell::canopen;
using namespace sortcell::conformance;
namespace cia = sortcell::canopen::cia402;

namespace {

const std::string kJoints =
    "joints: [{name: a, node_id: 5, counts_per_radian: 10000, lower: -3, upper: 3, velocity: 1.0, "
    "acceleration: 2.0},"
    " {name: b, node_id: 6, counts_per_radian: 4000, direction: -1, lower: -2, upper: 2, velocity: "
    "0.5, acceleration: 1.0}]";

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A bus whose drives the test can reach: the network stays with the test.
struct Rig {
  TestEnvironment env;
  std::shared_ptr<SimulatedNetwork> network;
  std::shared_ptr<JointBus> bus;
  Status configured;

  explicit Rig(const std::string& extra = "", std::vector<std::uint8_t> nodes = {5, 6},
               const std::function<void(SimulatedNetwork&)>& prepare = {}) {
    auto sim = make_simulated_bus(env.clock());
    REQUIRE(sim.ok());
    network = sim->network;
    for (auto n : nodes) network->add_drive(n);
    if (prepare) prepare(*network);
    static int counter = 0;
    const std::string name = "rig-" + std::to_string(++counter);
    provide_transport(name, std::move(sim->master));
    static auto lib = open_library(SORTCELL_TEST_PLUGIN);
    auto created = lib->create<JointBus>();
    REQUIRE(created.ok());
    bus = *created;
    auto params = check_params(*lib, "{transport: injected, interface: " + name + ", " + kJoints +
                                         (extra.empty() ? "" : ", " + extra) + "}");
    REQUIRE_MESSAGE(params.ok(), (params.ok() ? "" : to_error(params.problems).message));
    configured = bus->configure(env.context(), params.params);
  }
  ~Rig() {
    if (bus) bus->shutdown();
  }
  SimulatedDrive& drive(std::uint8_t node) { return *network->drive(node); }
  // SDO downloads the master sent to `node`, in order.
  std::vector<Sdo> downloads(std::uint8_t node) const {
    std::vector<Sdo> out;
    for (const auto& f : network->from_master())
      if (f.can_id == kSdoRx + node)
        if (auto s = decode_sdo(f, false); s && s->kind == Sdo::Kind::DownloadRequest)
          out.push_back(*s);
    return out;
  }
  // Lets simulated time pass on the network alone (the host is silent meanwhile).
  void host_silent_for(double seconds) {
    const double end = env.clock().now() + seconds;
    while (env.clock().now() < end) network->run_for(end - env.clock().now());
  }
};

bool wrote(const std::vector<Sdo>& writes, std::uint16_t index, std::uint8_t sub,
           std::uint32_t value) {
  return std::any_of(writes.begin(), writes.end(), [&](const Sdo& s) {
    return s.index == index && s.subindex == sub && s.value == value;
  });
}

}  // namespace

TEST_CASE("socketcan: the start-up sequence configures every drive and starts the network") {
  Rig rig(
      "host_node_id: 100, heartbeat_timeout: 0.35, drive_heartbeat: 0.1, following_window: 0.01");
  REQUIRE_MESSAGE(rig.configured.ok(), (rig.configured.ok() ? "" : rig.configured.message()));
  const auto& sent = rig.network->from_master();
  REQUIRE(sent.size() > 10);
  CHECK(to_candump(sent.front()) == "000#8000");  // NMT: everyone pre-operational
  for (std::uint8_t node : {5, 6}) {
    INFO("node " << int(node));
    const auto w = rig.downloads(node);
    CHECK(wrote(w, cia::kProducerHeartbeat, 0, 100));                  // 100 ms
    CHECK(wrote(w, cia::kConsumerHeartbeat, 1, (100u << 16) | 350u));  // host 100, 350 ms
    CHECK(wrote(w, cia::kModesOfOperation, 0, 1));                     // profile position
    CHECK(wrote(w, cia::kRpdo1Map, 1, 0x60400010));
    CHECK(wrote(w, cia::kRpdo1Map, 2, 0x607A0020));
    CHECK(wrote(w, cia::kTpdo1Map, 1, 0x60410010));
    CHECK(wrote(w, cia::kTpdo1Map, 2, 0x60640020));
    CHECK(wrote(w, cia::kTpdo1Comm, 1, kTpdo1 + node));
    CHECK(rig.drive(node).nmt_state() == NmtState::Operational);
    CHECK(rig.drive(node).read(cia::kProducerHeartbeat, 0) == 100u);
  }
  CHECK(rig.drive(5).read(cia::kFollowingWindow, 0) == 100u);  // 0.01 rad * 10000
  CHECK(rig.drive(6).read(cia::kFollowingWindow, 0) == 40u);
  const bool nmt_start = std::any_of(sent.begin(), sent.end(), [](const canopen::Frame& f) {
    return to_candump(f) == "000#0100";
  });
  const bool host_beat = std::any_of(
      sent.begin(), sent.end(), [](const canopen::Frame& f) { return to_candump(f) == "764#05"; });
  CHECK(nmt_start);
  CHECK(host_beat);
  // Enable: shutdown, switch on, enable operation through the controlword.
  REQUIRE(rig.bus->enable().ok());
  for (std::uint8_t node : {5, 6}) {
    CHECK(rig.drive(node).state() == cia::State::OperationEnabled);
    std::vector<std::uint32_t> cws;
    for (const auto& s : rig.downloads(node))
      if (s.index == cia::kControlword) cws.push_back(s.value);
    CHECK(cws ==
          std::vector<std::uint32_t>{cia::kCwShutdown, cia::kCwSwitchOn, cia::kCwEnableOperation});
  }
}

TEST_CASE("socketcan: a profile position move converts units and hands over set-points") {
  Rig rig;
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  const double t0 = rig.env.clock().now();
  auto moved = rig.bus->move({1.0, 0.25}, 0.0);
  REQUIRE_MESSAGE(moved.ok(), (moved.ok() ? "" : moved.message()));
  // Joint a: 1 rad at 1 rad/s, 2 rad/s^2 = 1.5 s; b is stretched to the same time.
  CHECK(rig.env.clock().now() - t0 == doctest::Approx(1.5).epsilon(0.05));
  CHECK(rig.drive(5).position() == doctest::Approx(10000));
  CHECK(rig.drive(6).position() == doctest::Approx(-1000));  // direction -1, 4000 counts/rad
  CHECK(rig.drive(5).set_points() == 1);
  CHECK(rig.drive(6).set_points() == 1);
  auto s = rig.bus->state();
  REQUIRE(s.ok());
  CHECK(s->positions[0] == doctest::Approx(1.0).epsilon(1e-4));
  CHECK(s->positions[1] == doctest::Approx(0.25).epsilon(1e-3));
  CHECK(s->faults.empty());
  // RPDO1: new set-point (0x3F) then the bit cleared (0x2F), both with the target.
  std::vector<std::string> rpdos;
  for (const auto& f : rig.network->from_master())
    if (f.can_id == kRpdo1 + 5) rpdos.push_back(to_candump(f));
  REQUIRE(rpdos.size() >= 3);
  CHECK(rpdos[rpdos.size() - 2] == "205#3F0010270000");
  CHECK(rpdos.back() == "205#2F0010270000");
  // Joint b's profile velocity was lowered so both arrive together.
  const auto v_b = rig.drive(6).read(cia::kProfileVelocity, 0);
  REQUIRE(v_b.has_value());
  // b: 0.25 rad in 1.5 s at 1 rad/s^2 cruises at (1.5 - sqrt(1.5^2 - 1)) / 2 = 0.191 rad/s.
  CHECK(*v_b == doctest::Approx(0.191 * 4000).epsilon(0.01));
}

TEST_CASE("socketcan: position feedback by SDO polling works the same") {
  Rig rig("feedback: sdo");
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  REQUIRE(rig.bus->move({-0.5, 0.25}, 0.0).ok());
  CHECK(rig.bus->state()->positions[0] == doctest::Approx(-0.5).epsilon(1e-4));
  CHECK((rig.drive(5).read(cia::kTpdo1Comm, 1).value() & 0x80000000u) != 0);  // TPDO left disabled
}

TEST_CASE("socketcan: EMCY from a drive stops every drive and is reported; reset recovers") {
  Rig rig;
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  rig.drive(6).fail_at(SimulatedDrive::Failure::Error, std::nullopt, 0.3 + rig.env.clock().now(),
                       kEmcyOverCurrent);
  auto r = rig.bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "joint 'b' (node 6)"));
  CHECK(contains(r.message(), "0x2310"));
  auto s = rig.bus->state();
  REQUIRE(s->faults.size() == 1);
  CHECK(s->faults[0].joint == "b");
  CHECK(contains(s->faults[0].reason, "EMCY"));
  CHECK(rig.drive(6).state() == cia::State::Fault);
  CHECK(rig.drive(5).state() == cia::State::QuickStopActive);
  CHECK_FALSE(rig.drive(5).moving());
  CHECK_FALSE(rig.bus->move({0.0, 0.0}, 0.0).ok());
  // Reset: a rising edge of bit 7 on the faulted drive, then re-enable.
  REQUIRE(rig.bus->reset().ok());
  std::vector<std::uint32_t> cws;
  for (const auto& w : rig.downloads(6))
    if (w.index == cia::kControlword) cws.push_back(w.value);
  REQUIRE(cws.size() >= 2);
  const auto edge = std::find(cws.begin(), cws.end(), cia::kCwFaultReset);
  REQUIRE(edge != cws.end());
  CHECK(*(edge - 1) == cia::kCwDisableVoltage);
  CHECK(rig.drive(6).state() == cia::State::OperationEnabled);
  CHECK(rig.bus->move({0.0, 0.0}, 0.0).ok());
}

TEST_CASE("socketcan: a drive reporting FAULT in its statusword is a fault even without EMCY") {
  Rig rig;
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  canopen::Frame tpdo =
      make_frame(kTpdo1 + 5, {0x18, 0x02, 0, 0, 0, 0});  // statusword 0x0218: fault
  rig.network->inject(tpdo);
  auto s = rig.bus->state();
  REQUIRE(s->faults.size() == 1);
  CHECK(contains(s->faults[0].reason, "FAULT"));
}

TEST_CASE("socketcan: a drive that goes silent mid-move is lost by its heartbeat") {
  Rig rig("heartbeat_timeout: 0.3");
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  const double t_fail = rig.env.clock().now() + 0.5;
  rig.drive(5).fail_at(SimulatedDrive::Failure::Silent, std::nullopt, t_fail);
  auto r = rig.bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "heartbeat lost"));
  const auto f = rig.bus->state()->faults.at(0);
  CHECK(f.joint == "a");
  CHECK(f.time - t_fail > 0.2);
  CHECK(f.time - t_fail < 0.45);
  // A silent drive cannot be reset; the fault stays.
  auto reset = rig.bus->reset();
  CHECK_FALSE(reset.ok());
  CHECK(contains(reset.message(), "no answer"));
  CHECK_FALSE(rig.bus->state()->faults.empty());
  // Once it answers again (power restored), reset brings it back.
  rig.drive(5).heal();
  CHECK(rig.bus->reset().ok());
}

TEST_CASE("socketcan: drives quick-stop on their own when the host's heartbeat stops") {
  Rig rig;
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  rig.host_silent_for(0.6);  // the host process "died": no heartbeats reach the drives
  CHECK(rig.drive(5).state() == cia::State::Fault);
  CHECK(rig.drive(5).read(cia::kErrorCode, 0) == kEmcyHeartbeat);
  CHECK(rig.drive(6).state() == cia::State::Fault);
  // The host comes back: it sees the EMCYs, refuses motion, and reset recovers.
  auto s = rig.bus->state();
  CHECK_FALSE(s->faults.empty());
  CHECK(contains(s->faults[0].reason, "0x8130"));
  REQUIRE(rig.bus->reset().ok());
  CHECK(rig.bus->move({0.1, 0.1}, 0.0).ok());
}

TEST_CASE("socketcan: a lost set-point and a following error are detected") {
  Rig rig("ack_timeout: 0.05");
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  rig.drive(6).fail(SimulatedDrive::Failure::LoseNextSetPoint);
  auto lost = rig.bus->move({0.5, 0.5}, 0.0);
  REQUIRE_FALSE(lost.ok());
  CHECK(contains(lost.message(), "no set-point acknowledge"));
  REQUIRE(rig.bus->reset().ok());
  rig.drive(5).fail(SimulatedDrive::Failure::Blocked);
  auto lag = rig.bus->move({1.5, 0.5}, 0.0);
  REQUIRE_FALSE(lag.ok());
  CHECK(contains(lag.message(), "following error"));
  CHECK(rig.drive(5).read(cia::kErrorCode, 0) == kEmcyFollowing);
}

TEST_CASE("socketcan: a bus error, the safety controller's frame and the stop command") {
  Rig rig("estop_frame: '010#01'");
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  rig.network->inject(
      make_frame(CAN_ERR_FLAG | 0x40 /* CAN_ERR_BUSOFF */, {0, 0, 0, 0, 0, 0, 0, 0}));
  auto r = rig.bus->move({0.5, 0.0}, 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.message(), "bus-off"));
  REQUIRE(rig.bus->reset().ok());

  rig.network->inject_at(rig.env.clock().now() + 0.2, make_frame(0x010, {0x01}));
  auto e = rig.bus->move({2.0, 0.0}, 0.0);
  REQUIRE_FALSE(e.ok());
  CHECK(contains(e.message(), "safety controller"));
  CHECK(rig.drive(5).state() == cia::State::QuickStopActive);
  CHECK_FALSE(rig.drive(5).moving());
  REQUIRE(rig.bus->reset().ok());

  auto* estop = dynamic_cast<bus::EmergencyStop*>(rig.bus.get());
  REQUIRE(estop);
  estop->emergency_stop("operator button");
  auto s = rig.bus->state();
  REQUIRE_FALSE(s->faults.empty());
  CHECK(contains(s->faults[0].reason, "operator button"));
  REQUIRE(rig.bus->reset().ok());
  REQUIRE(rig.bus->stop().ok());
  CHECK(rig.drive(5).state() == cia::State::QuickStopActive);
  CHECK_FALSE(rig.bus->move({0.0, 0.0}, 0.0).ok());
  REQUIRE(rig.bus->enable().ok());
  CHECK(rig.bus->move({0.0, 0.0}, 0.0).ok());
}

TEST_CASE("socketcan: a drive that never answers, or lacks an object, fails start-up clearly") {
  Rig missing("", {5});  // node 6 is not on the bus
  REQUIRE_FALSE(missing.configured.ok());
  CHECK(contains(missing.configured.message(), "node 6"));
  CHECK(contains(missing.configured.message(), "no answer"));
  // The master gave up with an SDO abort (timeout) to node 6.
  missing.network->run_for(0.001);
  const auto& sent = missing.network->from_master();
  const bool aborted = std::any_of(sent.begin(), sent.end(), [](const canopen::Frame& f) {
    auto s = decode_sdo(f, false);
    return f.can_id == kSdoRx + 6 && s && s->kind == Sdo::Kind::Abort && s->value == kAbortTimeout;
  });
  CHECK(aborted);

  Rig lacking("", {5, 6},
              [](SimulatedNetwork& n) { n.drive(6)->remove(cia::kFollowingWindow, 0); });
  REQUIRE_FALSE(lacking.configured.ok());
  CHECK(contains(lacking.configured.message(), "6065:00"));
  CHECK(contains(lacking.configured.message(), "does not exist"));
}

TEST_CASE("socketcan: malformed and unexpected frames are ignored with a warning") {
  Rig rig;
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  rig.network->inject(make_frame(kTpdo1 + 5, {0x37, 0x02, 0x00}));    // TPDO too short
  rig.network->inject(make_frame(kHeartbeat + 6, {0x05, 0x00}));      // heartbeat too long
  rig.network->inject(make_frame(kEmcy + 5, {0x10, 0x23}));           // EMCY too short
  rig.network->inject(make_frame(0x1F5, {1, 2, 3, 4, 5, 6}));         // unknown node
  rig.network->inject(make_frame(0x123, {}));                         // unknown COB-ID
  rig.network->inject(sdo_upload_response(5, 0x6041, 0, 0x0237, 2));  // unasked SDO answer
  rig.network->inject(sdo_abort(6, 0x6081, 0, kAbortRange, false));   // unasked abort
  auto moved = rig.bus->move({0.3, -0.3}, 0.0);
  REQUIRE_MESSAGE(moved.ok(), (moved.ok() ? "" : moved.message()));
  CHECK(rig.bus->state()->faults.empty());
  const std::string log = rig.env.log_text();
  CHECK(contains(log, "ignored frame 205#") == false);
  CHECK(contains(log, "TPDO1 carries 6 bytes"));
  CHECK(contains(log, "a heartbeat has 1 data byte"));
  CHECK(contains(log, "EMCY frame"));
  CHECK(contains(log, "unknown COB-ID"));
  CHECK(contains(log, "an SDO answer nobody asked for"));
}

TEST_CASE("socketcan: the candump log holds exactly the frames on the bus") {
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("sortcell-socketcan-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const auto log_path = dir / "move.log";
  std::vector<canopen::Frame> sent;
  {
    Rig rig("candump_log: " + log_path.string());
    REQUIRE(rig.configured.ok());
    REQUIRE(rig.bus->enable().ok());
    REQUIRE(rig.bus->move({0.4, 0.2}, 0.0).ok());
    rig.bus->shutdown();
    rig.network->run_for(0.001);  // let the network read what shutdown sent
    sent = rig.network->from_master();
  }
  std::ifstream in(log_path);
  std::vector<canopen::Frame> logged_tx;
  int lines = 0, rx = 0;
  double last_time = -1;
  for (std::string line; std::getline(in, line);) {
    auto parsed = parse_candump_line(line);
    REQUIRE_MESSAGE(parsed.ok(), line);
    ++lines;
    CHECK(parsed->interface == "socketpair");
    CHECK(parsed->time >= last_time);
    last_time = parsed->time;
    const auto f = decode_cob_id(parsed->frame.can_id).function;
    const bool from_host = f == Function::Nmt || f == Function::SdoRx || f == Function::Rpdo1 ||
                           parsed->frame.can_id == kHeartbeat + 127;
    if (from_host)
      logged_tx.push_back(parsed->frame);
    else
      ++rx;
  }
  CHECK(lines > 50);
  CHECK(rx > 10);
  REQUIRE(logged_tx.size() == sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) CHECK(logged_tx[i] == sent[i]);
  std::filesystem::remove_all(dir);
}

// Issue "drives that outlive the host": the host dies, or the safety controller
// sends its frame; every drive quick-stops on its own, and after either nothing
// moves until reset().
TEST_CASE("socketcan: drives that outlive the host stop within their consumer time, then hold") {
  Rig rig("estop_frame: '010#01'");
  REQUIRE(rig.configured.ok());
  REQUIRE(rig.bus->enable().ok());
  REQUIRE(rig.bus->move({0.3, -0.2}, 0.0).ok());
  // Each drive watches the host with the consumer time the bus configured (0x1016, ms).
  const double consumer =
      (rig.drive(5).read(cia::kConsumerHeartbeat, 1).value_or(0) & 0xFFFF) / 1000.0;
  REQUIRE(consumer > 0.0);
  CHECK(rig.drive(6).read(cia::kConsumerHeartbeat, 1) ==
        rig.drive(5).read(cia::kConsumerHeartbeat, 1));

  // The host dies: it sends nothing from now on. Every drive trips within its consumer time.
  const double died = rig.env.clock().now();
  std::map<std::uint8_t, double> tripped;
  while (rig.env.clock().now() < died + 3 * consumer && tripped.size() < 2) {
    rig.network->run_for(0.001);
    for (std::uint8_t node : {5, 6})
      if (!tripped.count(node) && rig.drive(node).state() == cia::State::Fault)
        tripped[node] = rig.env.clock().now();
  }
  REQUIRE(tripped.size() == 2);
  for (const auto& [node, at] : tripped) {
    CAPTURE(node);
    CHECK(at - died <= consumer + 0.002);
    CHECK(rig.drive(node).read(cia::kErrorCode, 0) == kEmcyHeartbeat);
    CHECK_FALSE(rig.drive(node).moving());
  }

  // Nothing moves until reset: the host is back, but motion is refused and no set-point goes out.
  const double held5 = rig.drive(5).position(), held6 = rig.drive(6).position();
  const int points5 = rig.drive(5).set_points(), points6 = rig.drive(6).set_points();
  auto refused = rig.bus->move({1.0, 1.0}, 0.0);
  REQUIRE_FALSE(refused.ok());
  CHECK(contains(refused.message(), "0x8130"));
  CHECK_FALSE(rig.bus->enable().ok());
  rig.host_silent_for(0.5);
  CHECK(rig.drive(5).position() == held5);
  CHECK(rig.drive(6).position() == held6);
  CHECK(rig.drive(5).set_points() == points5);
  CHECK(rig.drive(6).set_points() == points6);
  REQUIRE(rig.bus->reset().ok());
  CHECK(rig.bus->move({1.0, 1.0}, 0.0).ok());

  // The safety controller's frame while the arm stands: every drive quick-stops at once.
  rig.network->inject(make_frame(0x010, {0x01}));
  auto state = rig.bus->state();
  REQUIRE(state.ok());
  REQUIRE_FALSE(state->faults.empty());
  CHECK(contains(state->faults[0].reason, "emergency stop from the safety controller"));
  rig.host_silent_for(0.005);  // the quick-stop controlwords reach the drives
  CHECK(rig.drive(5).state() == cia::State::QuickStopActive);
  CHECK(rig.drive(6).state() == cia::State::QuickStopActive);
  const double at5 = rig.drive(5).position(), at6 = rig.drive(6).position();
  CHECK_FALSE(rig.bus->move({0.0, 0.0}, 0.0).ok());
  CHECK_FALSE(rig.bus->gripper(true).ok());
  rig.host_silent_for(0.2);
  CHECK(rig.drive(5).position() == at5);
  CHECK(rig.drive(6).position() == at6);
  REQUIRE(rig.bus->reset().ok());
  CHECK(rig.bus->move({0.0, 0.0}, 0.0).ok());
}
