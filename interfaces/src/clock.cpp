#include "sortcell/clock.hpp"

#include <chrono>
#include <thread>

namespace sortcell {

Clock::~Clock() = default;

namespace {
class RealClock final : public Clock {
 public:
  double now() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void sleep_for(double seconds) override {
    if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  }
  bool simulated() const override { return false; }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};
}  // namespace

std::unique_ptr<Clock> make_real_clock() { return std::make_unique<RealClock>(); }

void SimulatedClock::sleep_for(double seconds) {
  if (seconds <= 0) return;
  double current = now_.load();
  while (!now_.compare_exchange_weak(current, current + seconds)) {
  }
}

}  // namespace sortcell
