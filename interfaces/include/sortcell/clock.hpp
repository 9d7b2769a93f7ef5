// The time service. Everything that waits (motion, timeouts, timers, speech)
// waits on it, so tests run on simulated time and never sleep.
#pragma once

#include <atomic>
#include <memory>

namespace sortcell {

class Clock {
 public:
  virtual ~Clock();
  virtual double now() const = 0;                // seconds since the clock's start
  virtual void sleep_for(double seconds) = 0;    // simulated: advances time at once
  virtual bool simulated() const = 0;
};

// Wall-clock time (steady clock).
std::unique_ptr<Clock> make_real_clock();

// Time that moves only when someone waits on it: tests and evaluations.
class SimulatedClock final : public Clock {
 public:
  double now() const override { return now_.load(); }
  void sleep_for(double seconds) override;
  bool simulated() const override { return true; }
  void advance(double seconds) { sleep_for(seconds); }

 private:
  std::atomic<double> now_{0.0};
};

}  // namespace sortcell
