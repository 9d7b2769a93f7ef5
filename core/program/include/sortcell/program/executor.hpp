// The execution function: runs an execution matrix row by row on a JointBus,
// dispatching on each row's check code.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>

#include "sortcell/clock.hpp"
#include "sortcell/joint_bus.hpp"
#include "sortcell/program/safety.hpp"
#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::program {

// "INIT", "MOVE", ...; nullptr for a code the executor does not know.
const char* check_code_name(int code);

// Checks every row before anything runs: known check code, joint targets of
// the arm's size with finite values, finite non-negative durations.
Status validate(const ExecutionMatrix& matrix, std::size_t joint_count);

class Executor {
 public:
  struct Options {
    // PAUSE rows: waits for the operator; an error stops the program. Empty: go on at once.
    std::function<Status(const MatrixRow&)> on_pause;
    double timer_slice = 0.05;  // s: how often a TIMER looks at the stop flag
    // Safe motion: with the arm and the cell, check_motion() refuses a matrix
    // that breaks `limits` before its first row runs.
    const Kinematics* arm = nullptr;
    const CellGeometry* cell = nullptr;
    MotionLimits limits;
  };

  Executor() = default;
  explicit Executor(Options options) : options_(std::move(options)) {}

  // Runs the rows in order. Stops (and quick-stops the bus) when `stop` is set,
  // at the first bus error or fault, or before a row with an undefined check
  // code; the error names the row and its program line. `on_row` follows each
  // row that ran. The rows of one motion blend (no stop between them) on a bus
  // that offers bus::BlendedMotion.
  Status run(const ExecutionMatrix& matrix, JointBus& bus, Clock& clock,
             const std::atomic<bool>* stop = nullptr,
             std::function<void(const MatrixRow&)> on_row = {});

  std::size_t rows_done() const { return rows_done_; }

 private:
  Options options_;
  std::size_t rows_done_ = 0;
};

// A JointBus that only logs what it is told and keeps the joint state it would
// reach (for `--dry-run`). Configure it like any plugin.
std::unique_ptr<JointBus> make_dry_run_bus(std::size_t joint_count);

}  // namespace sortcell::program
