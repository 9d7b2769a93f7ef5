#include "sortcell/canopen/cia402.hpp"

namespace sortcell::canopen::cia402 {

const char* to_string(State state) {
  switch (state) {
    case State::NotReadyToSwitchOn: return "not ready to switch on";
    case State::SwitchOnDisabled: return "switch on disabled";
    case State::ReadyToSwitchOn: return "ready to switch on";
    case State::SwitchedOn: return "switched on";
    case State::OperationEnabled: return "operation enabled";
    case State::QuickStopActive: return "quick stop active";
    case State::FaultReactionActive: return "fault reaction active";
    case State::Fault: return "fault";
  }
  return "?";
}

State decode_statusword(std::uint16_t sw) {
  if ((sw & 0x004F) == 0x0000) return State::NotReadyToSwitchOn;
  if ((sw & 0x004F) == 0x0040) return State::SwitchOnDisabled;
  if ((sw & 0x006F) == 0x0021) return State::ReadyToSwitchOn;
  if ((sw & 0x006F) == 0x0023) return State::SwitchedOn;
  if ((sw & 0x006F) == 0x0027) return State::OperationEnabled;
  if ((sw & 0x006F) == 0x0007) return State::QuickStopActive;
  if ((sw & 0x004F) == 0x000F) return State::FaultReactionActive;
  if ((sw & 0x004F) == 0x0008) return State::Fault;
  return State::NotReadyToSwitchOn;  // reserved patterns: treat as not ready
}

std::uint16_t encode_state(State state) {
  switch (state) {
    case State::NotReadyToSwitchOn: return 0x0000;
    case State::SwitchOnDisabled: return 0x0040;
    case State::ReadyToSwitchOn: return 0x0021 | kSwQuickStop;
    case State::SwitchedOn: return 0x0023 | kSwQuickStop | kSwVoltageEnabled;
    case State::OperationEnabled: return 0x0027 | kSwQuickStop | kSwVoltageEnabled;
    case State::QuickStopActive: return 0x0007 | kSwVoltageEnabled;
    case State::FaultReactionActive: return 0x000F;
    case State::Fault: return 0x0008;
  }
  return 0;
}

namespace {
// Controlword command patterns (CiA 402 table "device control commands").
bool is_shutdown(std::uint16_t cw) { return (cw & 0x0087) == 0x0006; }
bool is_switch_on(std::uint16_t cw) { return (cw & 0x008F) == 0x0007; }
bool is_enable(std::uint16_t cw) { return (cw & 0x008F) == 0x000F; }
bool is_disable_voltage(std::uint16_t cw) { return (cw & 0x0082) == 0x0000; }
bool is_quick_stop(std::uint16_t cw) { return (cw & 0x0086) == 0x0002; }
}  // namespace

State next_state(State s, std::uint16_t cw, std::uint16_t previous) {
  const bool reset_edge = (cw & kCwFaultReset) && !(previous & kCwFaultReset);
  switch (s) {
    case State::NotReadyToSwitchOn:
      return State::SwitchOnDisabled;  // transition 1 happens by itself
    case State::SwitchOnDisabled:
      return is_shutdown(cw) ? State::ReadyToSwitchOn : s;  // 2
    case State::ReadyToSwitchOn:
      if (is_switch_on(cw)) return State::SwitchedOn;                    // 3
      if (is_enable(cw)) return State::OperationEnabled;                 // 3 + 4 (allowed)
      if (is_disable_voltage(cw) || is_quick_stop(cw)) return State::SwitchOnDisabled;  // 7
      return s;
    case State::SwitchedOn:
      if (is_enable(cw)) return State::OperationEnabled;                 // 4
      if (is_shutdown(cw)) return State::ReadyToSwitchOn;                // 6
      if (is_disable_voltage(cw) || is_quick_stop(cw)) return State::SwitchOnDisabled;  // 10
      return s;
    case State::OperationEnabled:
      if (is_enable(cw)) return s;
      if (is_switch_on(cw)) return State::SwitchedOn;                    // 5
      if (is_shutdown(cw)) return State::ReadyToSwitchOn;                // 8
      if (is_quick_stop(cw)) return State::QuickStopActive;              // 11
      if (is_disable_voltage(cw)) return State::SwitchOnDisabled;        // 9
      return s;
    case State::QuickStopActive:
      if (is_enable(cw)) return State::OperationEnabled;                 // 16
      if (is_disable_voltage(cw)) return State::SwitchOnDisabled;        // 12
      return s;
    case State::FaultReactionActive:
      return State::Fault;  // 14, by itself once the reaction is done
    case State::Fault:
      return reset_edge ? State::SwitchOnDisabled : s;                   // 15
  }
  return s;
}

std::optional<std::uint16_t> command_towards_enabled(State current) {
  switch (current) {
    case State::SwitchOnDisabled: return kCwShutdown;
    case State::ReadyToSwitchOn: return kCwSwitchOn;
    case State::SwitchedOn: return kCwEnableOperation;
    case State::QuickStopActive: return kCwDisableVoltage;  // back through switch on disabled
    case State::Fault: return kCwFaultReset;
    case State::OperationEnabled:
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace sortcell::canopen::cia402
