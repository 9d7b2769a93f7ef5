// Motion through a target without stopping there, which a JointBus may offer
// besides the interface (the rows of one MOVEL pass through one after another):
// `if (auto* b = dynamic_cast<sortcell::bus::BlendedMotion*>(&bus)) b->pass(q, t)`.
// A bus without it runs each row rest to rest with JointBus::move().
#pragma once

#include <vector>

#include "sortcell/result.hpp"

namespace sortcell::bus {

class BlendedMotion {
 public:
  virtual ~BlendedMotion();
  // Moves every joint at constant speed to `target`, arriving after `duration` s
  // (longer if a joint's velocity limit needs it) still moving: the next pass()
  // or move() continues from there. Refused like JointBus::move().
  virtual Status pass(const std::vector<double>& target, double duration) = 0;
};

}  // namespace sortcell::bus
