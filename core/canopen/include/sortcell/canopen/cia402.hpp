// CiA 402 drive profile: object indices, the power state machine
// (statusword decoding, controlword commands and transitions), profile position bits.
#pragma once

#include <cstdint>
#include <optional>

namespace sortcell::canopen::cia402 {

// Objects of the drive profile used here.
inline constexpr std::uint16_t kErrorCode = 0x603F, kControlword = 0x6040,
                               kStatusword = 0x6041, kQuickStopOption = 0x605A,
                               kModesOfOperation = 0x6060, kModesDisplay = 0x6061,
                               kPositionActual = 0x6064, kFollowingWindow = 0x6065,
                               kTargetPosition = 0x607A, kProfileVelocity = 0x6081,
                               kProfileAcceleration = 0x6083, kProfileDeceleration = 0x6084,
                               kQuickStopDeceleration = 0x6085, kDigitalInputs = 0x60FD,
                               kDigitalOutputs = 0x60FE;
// Communication objects (CiA 301) the master configures.
inline constexpr std::uint16_t kDeviceType = 0x1000, kErrorRegister = 0x1001,
                               kConsumerHeartbeat = 0x1016, kProducerHeartbeat = 0x1017,
                               kRpdo1Comm = 0x1400, kRpdo1Map = 0x1600, kTpdo1Comm = 0x1800,
                               kTpdo1Map = 0x1A00;

inline constexpr std::int8_t kProfilePositionMode = 1;

enum class State {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
};
const char* to_string(State state);

// Statusword bits.
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4, kSwQuickStop = 1u << 5,
                               kSwWarning = 1u << 7, kSwRemote = 1u << 9,
                               kSwTargetReached = 1u << 10, kSwSetPointAck = 1u << 12,
                               kSwFollowingError = 1u << 13;
// Controlword commands (bits 0-3, 7) and profile position bits (4-6, 8).
inline constexpr std::uint16_t kCwShutdown = 0x0006, kCwSwitchOn = 0x0007,
                               kCwEnableOperation = 0x000F, kCwDisableVoltage = 0x0000,
                               kCwQuickStop = 0x0002, kCwFaultReset = 0x0080,
                               kCwNewSetPoint = 1u << 4, kCwChangeImmediately = 1u << 5,
                               kCwRelative = 1u << 6, kCwHalt = 1u << 8;

State decode_statusword(std::uint16_t statusword);
// The state bits of a statusword for `state` (what a drive reports).
std::uint16_t encode_state(State state);

// What a drive does on a new controlword (CiA 402 figure "state machine"):
// `previous` is the last controlword, so a fault reset fires on bit 7's rising edge.
State next_state(State current, std::uint16_t controlword, std::uint16_t previous);

// The master's next controlword on the way from `current` to OperationEnabled;
// nullopt when already there or in a transient state the drive leaves by itself.
std::optional<std::uint16_t> command_towards_enabled(State current);

}  // namespace sortcell::canopen::cia402
