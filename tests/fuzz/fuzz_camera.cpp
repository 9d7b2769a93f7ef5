// libFuzzer target `fuzz_camera`: the entry point and what it checks are in fuzz_camera.hpp
// (shared with the regression test in regressions/).
#include "fuzz_camera.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sortcell::fuzz::fuzz_one_camera(data, size);
}
