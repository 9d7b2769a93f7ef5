add_executable(localfeatures_tests
  main.cpp
  test_milk.cpp
  test_pipeline.cpp)
target_link_libraries(localfeatures_tests PRIVATE sortcell::localfeatures sortcell::perception
                      sortcell::conformance
                      doctest::doctest)
target_compile_definitions(localfeatures_tests PRIVATE
  SORTCELL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
sortcell_target_defaults(localfeatures_tests)
add_test(NAME localfeatures_tests COMMAND localfeatures_tests)
set_tests_properties(localfeatures_tests PROPERTIES LABELS "unit")
