# The bad-input catalogue (docs/bad-input.md): cases.yaml run against the built sortcell.
add_executable(test_bad_input test_bad_input.cpp)
target_link_libraries(test_bad_input PRIVATE doctest::doctest yaml-cpp sortcell_test_support)
target_compile_definitions(test_bad_input PRIVATE
  SORTCELL_EXE="$<TARGET_FILE:sortcell>"
  SORTCELL_BAD_INPUT_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SORTCELL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  SORTCELL_BAD_INPUT_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
# The cases run the CLI with the plugins of the shipped fruit cell configs.
add_dependencies(test_bad_input sortcell)
foreach(plugin synthetic global text pocketsphinx topic-tree robot-language simulator)
  if(TARGET sortcell_plugin_${plugin})
    add_dependencies(test_bad_input sortcell_plugin_${plugin})
  endif()
endforeach()
sortcell_target_defaults(test_bad_input)
add_test(NAME bad_input COMMAND test_bad_input)
set_tests_properties(bad_input PROPERTIES LABELS "bad_input" TIMEOUT 1800)
