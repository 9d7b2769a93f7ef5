// libFuzzer target `fuzz_cell_config`: the entry point and what it checks are in
// fuzz_cell_config.hpp (shared with the regression test in regressions/).
#include "fuzz_cell_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_cell_config(data, size);
}
