// Intention -> robot-language source: one instantiated pick-and-place template
// per object, all objects of a round in one program.
#pragma once

#include <string>

#include "sortcell/types.hpp"

namespace sortcell::robot_language {

std::string emit_program(const Intention& intention);

}  // namespace sortcell::robot_language
