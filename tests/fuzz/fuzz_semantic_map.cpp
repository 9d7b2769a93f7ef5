// libFuzzer target `fuzz_semantic_map`: the entry point and what it checks are in
// fuzz_semantic_map.hpp (shared with the regression test in regressions/).
#include "fuzz_semantic_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_semantic_map(data, size);
}
