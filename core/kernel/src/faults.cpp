#include "sortcell/kernel/faults.hpp"

#include <cstdlib>
#include <sstream>

#include <spdlog/spdlog.h>

namespace sortcell::kernel {

Result<ArmedFaults::Points> ArmedFaults::parse(const std::string& spec) {
  Points faults;
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    int count = 1;
    if (eq != std::string::npos) {
      try {
        count = std::stoi(item.substr(eq + 1));
      } catch (const std::exception&) {
        return make_error("fault spec '" + item + "': expected point=N with a number N >= 1");
      }
      if (count < 1) return make_error("fault spec '" + item + "': N must be at least 1");
    }
    faults[item.substr(0, eq)] = count;
  }
  return faults;
}

ArmedFaults::Points ArmedFaults::from_environment() {
  const char* env = std::getenv("SORTCELL_FAULTS");
  if (!env) return {};
  auto parsed = parse(env);
  if (!parsed) {
    spdlog::warn("SORTCELL_FAULTS ignored: {}", parsed.message());
    return {};
  }
  return std::move(*parsed);
}

void ArmedFaults::arm(const std::string& point, int on_count) {
  std::lock_guard lock(mutex_);
  remaining_[point] = on_count;
}

bool ArmedFaults::fire(const std::string& point) {
  std::lock_guard lock(mutex_);
  auto it = remaining_.find(point);
  if (it == remaining_.end()) return false;
  if (--it->second > 0) return false;
  remaining_.erase(it);
  return true;
}

}  // namespace sortcell::kernel
