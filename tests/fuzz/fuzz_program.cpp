// libFuzzer target `fuzz_program`: the entry point and what it checks are in fuzz_program.hpp
// (shared with the regression test in regressions/).
#include "fuzz_program.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_program(data, size);
}
