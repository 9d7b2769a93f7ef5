#include "sortcell/program/stop_signal.hpp"

namespace sortcell::program {
namespace {

// Lock-free, so the handler may touch it (async-signal-safe).
std::atomic<std::atomic<bool>*> g_flag{nullptr};
static_assert(std::atomic<std::atomic<bool>*>::is_always_lock_free);

extern "C" void on_stop_signal(int) {
  if (auto* flag = g_flag.load()) flag->store(true);
}

}  // namespace

StopOnSignal::StopOnSignal(std::atomic<bool>& flag) : previous_flag_(g_flag.exchange(&flag)) {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  g_flag.store(previous_flag_);
}

}  // namespace sortcell::program
