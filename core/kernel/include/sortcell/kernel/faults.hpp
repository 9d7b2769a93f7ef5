// Fault injection points the tests arm: "point=N" fires on the N-th time the
// point is reached (once). Armed from code or from SORTCELL_FAULTS="a=1,b=3".
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "sortcell/plugin.hpp"

namespace sortcell::kernel {

class ArmedFaults final : public FaultInjector {
 public:
  using Points = std::map<std::string, int>;  // point -> calls until it fires
  explicit ArmedFaults(Points armed = {}) : remaining_(std::move(armed)) {}
  // Parses "point=N,point2=M"; a point without "=N" fires the first time.
  static Result<Points> parse(const std::string& spec);
  static Points from_environment();  // SORTCELL_FAULTS

  void arm(const std::string& point, int on_count = 1);
  bool fire(const std::string& point) override;

 private:
  std::mutex mutex_;
  Points remaining_;
};

}  // namespace sortcell::kernel
