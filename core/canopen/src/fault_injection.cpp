#include "sortcell/canopen/fault_injection.hpp"

namespace sortcell::canopen {

const char* to_string(InjectedFault::Kind kind) {
  switch (kind) {
    case InjectedFault::Kind::Silent: return "silent";
    case InjectedFault::Kind::Error: return "error";
    case InjectedFault::Kind::LostCommand: return "lost_command";
    case InjectedFault::Kind::FollowingError: return "following_error";
    case InjectedFault::Kind::EmergencyStop: return "emergency_stop";
    case InjectedFault::Kind::BusError: return "bus_error";
  }
  return "?";
}

bool InjectedFault::due(int command, double now) const {
  if (fired) return false;
  if (at_time) return now >= *at_time;
  if (at_command) return command >= *at_command;
  return command >= 1;
}

namespace {
Error at(const YAML::Node& node, const std::string& where, const std::string& message) {
  const auto mark = node.Mark();
  std::string pos;
  if (!mark.is_null()) pos = " (line " + std::to_string(mark.line + 1) + ", column " +
                             std::to_string(mark.column + 1) + ")";
  return make_error(where + pos + ": " + message);
}
}  // namespace

Result<std::vector<InjectedFault>> parse_injected_faults(const YAML::Node& node,
                                                         const std::string& where) {
  std::vector<InjectedFault> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsSequence())
    return at(node, where, "expected a list of faults, e.g. [{kind: error, joint: j2, at_command: 2}]");
  for (const auto& item : node) {
    if (!item.IsMap()) return at(item, where, "each fault is a map with 'kind' and a trigger");
    InjectedFault f;
    bool have_kind = false;
    for (const auto& kv : item) {
      const auto key = kv.first.as<std::string>();
      const auto& v = kv.second;
      try {
        if (key == "kind") {
          const auto k = v.as<std::string>();
          using K = InjectedFault::Kind;
          static const std::pair<const char*, K> kinds[] = {
              {"silent", K::Silent},
              {"error", K::Error},
              {"lost_command", K::LostCommand},
              {"following_error", K::FollowingError},
              {"emergency_stop", K::EmergencyStop},
              {"bus_error", K::BusError}};
          have_kind = false;
          for (const auto& [name, kind] : kinds)
            if (k == name) f.kind = kind, have_kind = true;
          if (!have_kind)
            return at(v, where, "unknown fault kind '" + k +
                                    "'; expected silent, error, lost_command, following_error, "
                                    "emergency_stop or bus_error");
        } else if (key == "joint") {
          f.joint = v.as<std::string>();
        } else if (key == "at_time") {
          f.at_time = v.as<double>();
          if (*f.at_time < 0) return at(v, where, "at_time must be >= 0 s");
        } else if (key == "at_command") {
          f.at_command = v.as<int>();
          if (*f.at_command < 1) return at(v, where, "at_command counts moves from 1");
        } else if (key == "code") {
          const auto c = v.as<unsigned>();
          if (c > 0xFFFF) return at(v, where, "code is a 16-bit EMCY error code");
          f.code = static_cast<std::uint16_t>(c);
        } else {
          return at(kv.first, where, "unknown key '" + key +
                                         "'; expected kind, joint, at_time, at_command, code");
        }
      } catch (const YAML::Exception&) {
        return at(v, where, "'" + key + "' has the wrong type");
      }
    }
    if (!have_kind) return at(item, where, "a fault needs a 'kind'");
    if (f.at_time && f.at_command) return at(item, where, "give at_time or at_command, not both");
    if (!f.whole_bus() && f.joint.empty())
      return at(item, where, std::string("a '") + to_string(f.kind) + "' fault needs a 'joint'");
    out.push_back(f);
  }
  return out;
}

}  // namespace sortcell::canopen
