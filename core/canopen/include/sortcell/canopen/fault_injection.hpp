// Faults a joint bus can be told to have (both the simulator and the simulated
// CANopen drives read the same YAML list), for tests and failure drills:
//
//   faults:
//     - {kind: error, joint: j2, at_command: 2, code: 0x2310}
//     - {kind: silent, joint: j3, at_time: 4.5}
//
// kinds: silent (a joint stops responding), error (a joint reports an error),
// lost_command (a joint misses one motion command), following_error (a joint
// is blocked and lags its command), emergency_stop, bus_error (whole bus).
// A trigger is at_time (kernel clock, s) or at_command (the n-th move, 1-based);
// neither means "at the first move". Each fault fires once.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sortcell/result.hpp"

namespace sortcell::canopen {

struct InjectedFault {
  enum class Kind { Silent, Error, LostCommand, FollowingError, EmergencyStop, BusError };
  Kind kind = Kind::Error;
  std::string joint;                 // empty for emergency_stop and bus_error
  std::optional<double> at_time;     // kernel clock seconds
  std::optional<int> at_command;     // 1-based move count
  std::uint16_t code = 0x1000;       // EMCY error code for kind error
  bool fired = false;

  bool whole_bus() const { return kind == Kind::EmergencyStop || kind == Kind::BusError; }
  // Due at the `command`-th move (1-based), reached at time `now`?
  bool due(int command, double now) const;
};
const char* to_string(InjectedFault::Kind kind);

// Parses the `faults` list; `where` names the parameter in messages. Errors
// carry the node's line and column.
Result<std::vector<InjectedFault>> parse_injected_faults(const YAML::Node& node,
                                                         const std::string& where);

}  // namespace sortcell::canopen
