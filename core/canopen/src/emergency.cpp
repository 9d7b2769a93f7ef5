#include "sortcell/bus/emergency.hpp"

#include "sortcell/bus/blended_motion.hpp"

namespace sortcell::bus {

// One home for the type information of the bus capabilities (dynamic_cast across libraries).
EmergencyStop::~EmergencyStop() = default;
BlendedMotion::~BlendedMotion() = default;

}  // namespace sortcell::bus
