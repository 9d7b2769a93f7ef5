#include "sortcell/bus/emergency.hpp"

namespace sortcell::bus {

EmergencyStop::~EmergencyStop() = default;  // one home for the type information

}  // namespace sortcell::bus
