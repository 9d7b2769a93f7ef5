# The fuzz regression test: every finding's input (and every seed) replayed
# through the same entry points as the libFuzzer targets, built with the
# project's normal compiler. Added from tests/CMakeLists.txt.
include(../SortcellFuzzEntries.cmake)
if(NOT TARGET robot_language_core OR NOT TARGET sortcell_plugin_topic-tree)
  message(STATUS "fuzz regressions: skipped (robot-language or topic-tree plugin not built)")
  return()
endif()
add_executable(test_fuzz_regressions test_regressions.cpp)
sortcell_fuzz_entry_deps(test_fuzz_regressions all)
target_link_libraries(test_fuzz_regressions PRIVATE doctest::doctest)
target_compile_definitions(test_fuzz_regressions PRIVATE SORTCELL_FUZZ_DIR="${SORTCELL_FUZZ_DIR}")
sortcell_target_defaults(test_fuzz_regressions)
add_test(NAME fuzz.regressions COMMAND test_fuzz_regressions)
set_tests_properties(fuzz.regressions PROPERTIES LABELS "unit;regression")
