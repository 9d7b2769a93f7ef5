// Shared by the fake plugins: `fail_on` lists the calls that return an error,
// `throw_on` the calls that throw, so the kernel's error paths can be tested.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "sortcell/plugin.hpp"

namespace sortcell::fakes {

inline ParamSpecs failure_params() {
  return {param_strings("fail_on", {}, "calls that return an error (configure, or a domain call)"),
          param_strings("throw_on", {}, "calls that throw an exception")};
}

class Failures {
 public:
  void load(const Params& p) {
    fail_ = p.get_strings("fail_on");
    throw_ = p.get_strings("throw_on");
  }
  // An error for `call` when asked to fail; throws when asked to throw.
  Status check(const std::string& call) const {
    if (std::find(throw_.begin(), throw_.end(), call) != throw_.end())
      throw std::runtime_error("fake failure thrown in " + call);
    if (std::find(fail_.begin(), fail_.end(), call) != fail_.end())
      return make_error("fake failure in " + call + " (fail_on)");
    return {};
  }

 private:
  std::vector<std::string> fail_, throw_;
};

}  // namespace sortcell::fakes
