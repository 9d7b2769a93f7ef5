// libFuzzer target `fuzz_understanding_zh`: the entry point and what it checks are in
// fuzz_understanding.hpp (shared with the regression test in regressions/).
#include "fuzz_understanding.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_understanding_zh(data, size);
}
