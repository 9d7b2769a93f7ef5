// libFuzzer target `fuzz_rule_base`: the entry point and what it checks are in fuzz_rule_base.hpp
// (shared with the regression test in regressions/).
#include "fuzz_rule_base.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_rule_base(data, size);
}
