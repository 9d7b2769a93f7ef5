#include <doctest/doctest.h>

#include "sortcell/canopen/simulated_drive.hpp"

using namespace sortcell;
using namespace sortcell::canopen;
using namespace sortcell::canopen::cia402;

namespace {
struct Rig {
  SimulatedClock clock;
  SimulatedBus bus;
  SimulatedDrive* drive = nullptr;
  Rig() {
    auto b = make_simulated_bus(clock);
    REQUIRE(b.ok());
    bus = std::move(*b);
    drive = &bus.network->add_drive(3);
  }
  // Waits for the SDO answer of node 3, skipping other frames.
  Sdo transfer(const Frame& request) {
    REQUIRE(bus.master->send(request).ok());
    for (int i = 0; i < 1000; ++i) {
      auto got = bus.master->receive(0.1);
      REQUIRE(got.ok());
      REQUIRE(got->has_value());
      if ((**got).can_id == kSdoTx + 3) {
        auto sdo = decode_sdo(**got, true);
        REQUIRE(sdo.ok());
        return *sdo;
      }
    }
    FAIL("no SDO answer");
    return {};
  }
  void write(std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    const Sdo r = transfer(sdo_download(3, index, sub, v, size));
    REQUIRE(r.kind == Sdo::Kind::DownloadResponse);
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub = 0) {
    const Sdo r = transfer(sdo_upload_request(3, index, sub));
    REQUIRE(r.kind == Sdo::Kind::UploadResponse);
    return r.value;
  }
  void run(double seconds) {
    const double end = clock.now() + seconds;
    while (clock.now() < end) (void)bus.master->receive(end - clock.now());
  }
  void enable() {
    write(kModesOfOperation, 0, 1, 1);
    write(kControlword, 0, kCwShutdown, 2);
    write(kControlword, 0, kCwSwitchOn, 2);
    write(kControlword, 0, kCwEnableOperation, 2);
    REQUIRE(drive->state() == State::OperationEnabled);
  }
};
}  // namespace

TEST_CASE("simulated drive: SDO reads, writes and aborts") {
  Rig rig;
  CHECK(rig.read(kDeviceType) == 0x00020192);
  CHECK(decode_statusword(static_cast<std::uint16_t>(rig.read(kStatusword))) == State::SwitchOnDisabled);
  CHECK(rig.transfer(sdo_upload_request(3, 0x2345, 0)).value == kAbortNoObject);
  CHECK(rig.transfer(sdo_download(3, kStatusword, 0, 1, 2)).value == kAbortReadOnly);
  CHECK(rig.transfer(sdo_download(3, kProfileVelocity, 0, 1, 2)).value == kAbortLength);
  CHECK(rig.transfer(sdo_download(3, kTpdo1Map, 1, 0x12340020, 4)).value == 0x06040041);
  rig.write(kProfileVelocity, 0, 4321, 4);
  CHECK(rig.read(kProfileVelocity) == 4321);
}

TEST_CASE("simulated drive: boot-up, NMT start, heartbeat producer") {
  Rig rig;
  auto first = rig.bus.master->receive(0.01);
  REQUIRE(first.ok());
  REQUIRE(first->has_value());
  CHECK(to_candump(**first) == "703#00");  // boot-up
  rig.write(kProducerHeartbeat, 0, 100, 2);
  REQUIRE(rig.bus.master->send(nmt(NmtCommand::Start, 0)).ok());
  int beats = 0;
  const double end = rig.clock.now() + 1.0;
  while (rig.clock.now() < end) {
    auto got = rig.bus.master->receive(end - rig.clock.now());
    REQUIRE(got.ok());
    if (got->has_value() && (**got).can_id == 0x703) {
      CHECK((**got).data[0] == 0x05);
      ++beats;
    }
  }
  CHECK(rig.drive->nmt_state() == NmtState::Operational);
  CHECK(beats >= 9);
  CHECK(beats <= 11);
}

TEST_CASE("simulated drive: profile position move with the set-point handshake") {
  Rig rig;
  rig.enable();
  rig.write(kProfileVelocity, 0, 20000, 4);
  rig.write(kProfileAcceleration, 0, 100000, 4);
  rig.write(kTargetPosition, 0, 10000, 4);
  rig.write(kControlword, 0, kCwEnableOperation | kCwNewSetPoint, 2);
  auto sw = static_cast<std::uint16_t>(rig.read(kStatusword));
  CHECK((sw & kSwSetPointAck));
  CHECK_FALSE((sw & kSwTargetReached));
  rig.write(kControlword, 0, kCwEnableOperation, 2);
  CHECK_FALSE((rig.read(kStatusword) & kSwSetPointAck));
  const double t0 = rig.clock.now();
  while (!(rig.read(kStatusword) & kSwTargetReached)) {
    rig.run(0.01);
    REQUIRE(rig.clock.now() - t0 < 5.0);
  }
  // 10000 counts at 20000 counts/s with 100000 counts/s^2: 0.2 s ramps + 0.3 s cruise = 0.7 s.
  CHECK(rig.clock.now() - t0 == doctest::Approx(0.7).epsilon(0.05));
  CHECK(as_signed(rig.read(kPositionActual)) == 10000);
}

TEST_CASE("simulated drive: quick stop halts motion, fault reset needs a rising edge") {
  Rig rig;
  rig.enable();
  rig.write(kTargetPosition, 0, 100000, 4);
  rig.write(kControlword, 0, kCwEnableOperation | kCwNewSetPoint, 2);
  rig.run(0.2);
  CHECK(rig.drive->moving());
  rig.write(kControlword, 0, kCwQuickStop, 2);
  rig.run(0.2);
  CHECK(rig.drive->state() == State::QuickStopActive);
  CHECK_FALSE(rig.drive->moving());
  const double where = rig.drive->position();
  rig.run(0.2);
  CHECK(rig.drive->position() == where);

  rig.drive->fail(SimulatedDrive::Failure::Error, kEmcyOverCurrent);
  rig.run(0.01);
  CHECK(rig.drive->state() == State::Fault);
  CHECK(rig.read(kErrorCode) == kEmcyOverCurrent);
  rig.write(kControlword, 0, kCwFaultReset, 2);
  CHECK(rig.drive->state() == State::SwitchOnDisabled);
  CHECK(rig.read(kErrorCode) == 0);
}

TEST_CASE("simulated drive: heartbeat consumer trips when the host goes quiet") {
  Rig rig;
  rig.enable();
  rig.write(kConsumerHeartbeat, 1, (0x7Fu << 16) | 300u, 4);  // host node 127, 300 ms
  REQUIRE(rig.bus.master->send(heartbeat(0x7F, NmtState::Operational)).ok());
  rig.run(0.2);
  CHECK(rig.drive->state() == State::OperationEnabled);
  std::vector<Frame> seen;
  const double end = rig.clock.now() + 0.5;
  while (rig.clock.now() < end) {
    auto got = rig.bus.master->receive(end - rig.clock.now());
    REQUIRE(got.ok());
    if (got->has_value()) seen.push_back(**got);
  }
  CHECK(rig.drive->state() == State::Fault);
  bool emcy_seen = false;
  for (const auto& f : seen)
    if (f.can_id == kEmcy + 3 && decode_emcy(f)->code == kEmcyHeartbeat) emcy_seen = true;
  CHECK(emcy_seen);
}

TEST_CASE("simulated drive: a blocked axis raises a following error") {
  Rig rig;
  rig.enable();
  rig.write(kFollowingWindow, 0, 500, 4);
  rig.drive->fail(SimulatedDrive::Failure::Blocked);
  rig.write(kTargetPosition, 0, 10000, 4);
  rig.write(kControlword, 0, kCwEnableOperation | kCwNewSetPoint, 2);
  rig.run(0.5);
  CHECK(rig.drive->state() == State::Fault);
  CHECK(rig.read(kErrorCode) == kEmcyFollowing);
  CHECK((rig.read(kStatusword) & kSwFollowingError));
}

TEST_CASE("simulated drive: RPDO with a short frame raises EMCY 0x8210, TPDO reports state") {
  Rig rig;
  rig.enable();
  REQUIRE(rig.bus.master->send(nmt(NmtCommand::Start, 3)).ok());
  rig.write(kTpdo1Comm, 5, 50, 2);  // event timer 50 ms
  bool tpdo = false, short_emcy = false;
  REQUIRE(rig.bus.master->send(make_frame(kRpdo1 + 3, {0x1F, 0x00})).ok());
  const double end = rig.clock.now() + 0.2;
  while (rig.clock.now() < end) {
    auto got = rig.bus.master->receive(end - rig.clock.now());
    REQUIRE(got.ok());
    if (!got->has_value()) continue;
    const Frame& f = **got;
    if (f.can_id == kTpdo1 + 3 && f.can_dlc == 6) tpdo = true;
    if (f.can_id == kEmcy + 3 && decode_emcy(f)->code == kEmcyPdoLength) short_emcy = true;
  }
  CHECK(tpdo);
  CHECK(short_emcy);
  CHECK(rig.drive->set_points() == 0);
  // A full RPDO: controlword with new set-point + target 2000.
  Frame r = make_frame(kRpdo1 + 3, {0x1F, 0x00, 0, 0, 0, 0});
  put_le(r.data + 2, 2000, 4);
  REQUIRE(rig.bus.master->send(r).ok());
  rig.run(0.01);
  CHECK(rig.drive->set_points() == 1);
}
