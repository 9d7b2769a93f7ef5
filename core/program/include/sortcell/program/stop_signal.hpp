// SIGINT and SIGTERM as stop requests: while a StopOnSignal lives, either
// signal sets the flag the executor and the joint buses watch (the motion
// stops within one control period), instead of killing the process mid-move.
#pragma once

#include <atomic>
#include <csignal>

namespace sortcell::program {

class StopOnSignal {
 public:
  explicit StopOnSignal(std::atomic<bool>& flag);
  ~StopOnSignal();  // the previous handlers again
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  std::atomic<bool>* previous_flag_;
  struct sigaction previous_int_ {
  }, previous_term_{};
};

}  // namespace sortcell::program
