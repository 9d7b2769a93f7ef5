add_executable(understanding_tests
  main.cpp
  test_lexical.cpp
  test_understanding.cpp
  test_guidance.cpp)
target_link_libraries(understanding_tests PRIVATE sortcell::understanding doctest::doctest)
target_compile_definitions(understanding_tests PRIVATE
  SORTCELL_TEST_LEXICON_DIR="${PROJECT_SOURCE_DIR}/configs/lexicon"
  SORTCELL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
sortcell_target_defaults(understanding_tests)
add_test(NAME understanding_tests COMMAND understanding_tests)
set_tests_properties(understanding_tests PROPERTIES LABELS "unit")
