// libFuzzer target `fuzz_can`: the entry point and what it checks are in fuzz_can.hpp
// (shared with the regression test in regressions/).
#include "fuzz_can.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_can(data, size);
}
