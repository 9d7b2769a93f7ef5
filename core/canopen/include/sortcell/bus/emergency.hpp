// An emergency-stop input a JointBus may offer besides the interface:
// `if (auto* e = dynamic_cast<sortcell::bus::EmergencyStop*>(bus.get())) e->emergency_stop("...")`.
// It quick-stops every joint at once and counts as a fault: motion is refused until reset().
#pragma once

#include <string>

namespace sortcell::bus {

class EmergencyStop {
 public:
  virtual ~EmergencyStop();
  // Safe from any thread, also while another thread is inside a blocking move.
  virtual void emergency_stop(const std::string& reason) = 0;
};

}  // namespace sortcell::bus
