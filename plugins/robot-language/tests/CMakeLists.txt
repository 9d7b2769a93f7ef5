add_executable(test_robot_language test_main.cpp test_parser.cpp test_compiler.cpp)
target_link_libraries(test_robot_language PRIVATE robot_language_core sortcell::program doctest::doctest)
target_compile_definitions(test_robot_language PRIVATE
  SORTCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sortcell_target_defaults(test_robot_language)
add_test(NAME robot_language.unit COMMAND test_robot_language)
set_tests_properties(robot_language.unit PROPERTIES LABELS unit)

sortcell_add_contract_test(test_robot_language_contract
  PLUGIN sortcell_plugin_robot-language
  SOURCES test_contract.cpp
  LIBRARIES sortcell::kinematics)
target_compile_definitions(test_robot_language_contract PRIVATE
  SORTCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sortcell_target_defaults(test_robot_language_contract)
