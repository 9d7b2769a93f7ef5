// libFuzzer target `fuzz_pcd`: the entry point and what it checks are in fuzz_pcd.hpp
// (shared with the regression test in regressions/).
#include "fuzz_pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_pcd(data, size);
}
