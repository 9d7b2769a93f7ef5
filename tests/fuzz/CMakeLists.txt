# libFuzzer targets, one per parser (SORTCELL_FUZZ=ON; tools/fuzz.sh configures
# and runs them). The whole build must be compiled with clang and
# -fsanitize=fuzzer-no-link,address,undefined so the parsers are instrumented;
# each target adds libFuzzer's main. The entry points live in fuzz_<name>.hpp,
# shared with the regression test of regressions/ (built in the normal build).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SORTCELL_FUZZ needs clang (libFuzzer); run tools/fuzz.sh")
endif()
include(SortcellFuzzEntries.cmake)

foreach(name IN LISTS SORTCELL_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  sortcell_fuzz_entry_deps(fuzz_${name} ${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  sortcell_target_defaults(fuzz_${name})
endforeach()
add_custom_target(fuzz_all)
foreach(name IN LISTS SORTCELL_FUZZ_TARGETS)
  add_dependencies(fuzz_all fuzz_${name})
endforeach()
