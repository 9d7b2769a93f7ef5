#pragma once

#include <vector>

#include "sortcell/plugin.hpp"

namespace sortcell {

// Joints and gripper of the arm: a simulator or real drives.
// Every call that moves blocks on the kernel's clock until the motion ends or
// a fault stops it; after a fault every motion is refused until reset().
class JointBus : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.JointBus";
  static constexpr std::uint32_t kInterfaceVersion = 1;
  ~JointBus() override;

  Status enable() { return guarded("enable", [&] { return do_enable(); }); }
  // Moves all joints to `target`, arriving after `duration` s (0: as fast as limits allow).
  Status move(const std::vector<double>& target, double duration) {
    return guarded("move", [&] { return do_move(target, duration); });
  }
  Status gripper(bool close) { return guarded("gripper", [&] { return do_gripper(close); }); }
  Result<JointState> state() { return guarded("state", [&] { return do_state(); }); }
  Status stop() { return guarded("stop", [&] { return do_stop(); }); }   // quick stop
  Status reset() { return guarded("reset", [&] { return do_reset(); }); }  // clear faults, re-enable

 protected:
  virtual Status do_enable() = 0;
  virtual Status do_move(const std::vector<double>& target, double duration) = 0;
  virtual Status do_gripper(bool close) = 0;
  virtual Result<JointState> do_state() = 0;
  virtual Status do_stop() = 0;
  virtual Status do_reset() = 0;
};

}  // namespace sortcell
