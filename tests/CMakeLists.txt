# Kernel tests: loader, config, fault points, the contract suite run on the fakes.
add_subdirectory(fakes)

set(SORTCELL_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")

add_executable(test_kernel
  kernel/main.cpp
  kernel/test_loader.cpp
  kernel/test_config.cpp
  kernel/test_faults.cpp
  kernel/test_fake_contracts.cpp
  kernel/test_trust.cpp)
target_link_libraries(test_kernel PRIVATE sortcell_kernel sortcell::conformance doctest::doctest)
target_compile_definitions(test_kernel PRIVATE
  SORTCELL_FAKE_PLUGIN_DIR="${SORTCELL_FAKE_PLUGIN_DIR}"
  SORTCELL_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_kernel
  sortcell_plugin_fake_scene_source sortcell_plugin_fake_recogniser sortcell_plugin_fake_speech
  sortcell_plugin_fake_rule_matcher sortcell_plugin_fake_language sortcell_plugin_fake_joint_bus
  sortcell_plugin_broken_abi sortcell_plugin_broken_magic sortcell_plugin_broken_size
  sortcell_plugin_broken_nosymbol)
sortcell_target_defaults(test_kernel)
add_test(NAME kernel COMMAND test_kernel)
set_tests_properties(kernel PROPERTIES LABELS "unit")

# Every shipped config must pass `sortcell config check` (no config ever rots).
file(GLOB shipped_configs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/configs/*.yaml")
foreach(cfg IN LISTS shipped_configs)
  get_filename_component(cfg_name "${cfg}" NAME_WE)
  add_test(NAME config_check.${cfg_name} COMMAND sortcell config check "${cfg}")
  set_tests_properties(config_check.${cfg_name} PROPERTIES LABELS "config")
endforeach()

# Tests that run the real executable as a child process (tests/support).
add_library(sortcell_test_support INTERFACE)
target_include_directories(sortcell_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/support")

# Malformed inputs of every kind, run through the CLI (tests/bad_input/cases.yaml).
add_subdirectory(bad_input)

# The session, closed loop with the real plugins (slow: labelled `session`).
add_executable(test_session session/test_session.cpp)
target_link_libraries(test_session PRIVATE sortcell_kernel sortcell::conformance doctest::doctest)
target_compile_definitions(test_session PRIVATE SORTCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sortcell_target_defaults(test_session)
add_test(NAME session COMMAND test_session)
set_tests_properties(session PROPERTIES LABELS "session")

# Killed (kill -9 through the fault points) and restarted; a stop while moving.
add_executable(test_restart session/test_restart.cpp)
target_link_libraries(test_restart PRIVATE sortcell_kernel sortcell::conformance doctest::doctest
  nlohmann_json::nlohmann_json sortcell_test_support)
target_compile_definitions(test_restart PRIVATE
  SORTCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SORTCELL_CLI="$<TARGET_FILE:sortcell>")
add_dependencies(test_restart sortcell)
sortcell_target_defaults(test_restart)
add_test(NAME session.restart COMMAND test_restart)
set_tests_properties(session.restart PROPERTIES LABELS "session")

# Every fuzz finding, replayed (tests/fuzz/regressions).
add_subdirectory(fuzz/regressions)
