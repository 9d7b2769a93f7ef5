#include <doctest/doctest.h>

#include "sortcell/canopen/cia402.hpp"

using namespace sortcell::canopen::cia402;

TEST_CASE("statusword patterns decode to the CiA 402 states and back") {
  CHECK(decode_statusword(0x0000) == State::NotReadyToSwitchOn);
  CHECK(decode_statusword(0x0250) == State::SwitchOnDisabled);
  CHECK(decode_statusword(0x0231) == State::ReadyToSwitchOn);
  CHECK(decode_statusword(0x0233) == State::SwitchedOn);
  CHECK(decode_statusword(0x0237) == State::OperationEnabled);
  CHECK(decode_statusword(0x1637) == State::OperationEnabled);  // with ack and target reached
  CHECK(decode_statusword(0x0217) == State::QuickStopActive);
  CHECK(decode_statusword(0x021F) == State::FaultReactionActive);
  CHECK(decode_statusword(0x0218) == State::Fault);
  for (State s : {State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn,
                  State::OperationEnabled, State::QuickStopActive, State::FaultReactionActive,
                  State::Fault})
    CHECK(decode_statusword(encode_state(s)) == s);
}

TEST_CASE("the master's commands walk a drive to operation enabled") {
  State s = State::SwitchOnDisabled;
  std::uint16_t cw = 0;
  int steps = 0;
  while (auto next = command_towards_enabled(s)) {
    s = next_state(s, *next, cw);
    cw = *next;
    REQUIRE(++steps < 6);
  }
  CHECK(s == State::OperationEnabled);
  CHECK(steps == 3);  // shutdown, switch on, enable operation
}

TEST_CASE("quick stop, disable and fault reset on a rising edge only") {
  CHECK(next_state(State::OperationEnabled, kCwQuickStop, kCwEnableOperation) == State::QuickStopActive);
  CHECK(next_state(State::QuickStopActive, kCwEnableOperation, kCwQuickStop) == State::OperationEnabled);
  CHECK(next_state(State::OperationEnabled, kCwDisableVoltage, kCwEnableOperation) == State::SwitchOnDisabled);
  CHECK(next_state(State::OperationEnabled, kCwShutdown, kCwEnableOperation) == State::ReadyToSwitchOn);
  // Enable with the new set-point bit is still "enable operation".
  CHECK(next_state(State::OperationEnabled, kCwEnableOperation | kCwNewSetPoint, kCwEnableOperation) == State::OperationEnabled);
  CHECK(next_state(State::Fault, kCwFaultReset, 0) == State::SwitchOnDisabled);
  CHECK(next_state(State::Fault, kCwFaultReset, kCwFaultReset) == State::Fault);  // no edge
  CHECK(next_state(State::Fault, kCwEnableOperation, 0) == State::Fault);
  CHECK(next_state(State::FaultReactionActive, 0, 0) == State::Fault);
  CHECK(command_towards_enabled(State::Fault) == kCwFaultReset);
}
