include(GNUInstallDirs)

# sortcell_add_plugin(<name> SOURCES ... [LIBRARIES ...] [OUTPUT_DIRECTORY dir] [NO_INSTALL])
#   Builds the plugin library lib/sortcell/plugins/libsortcell_<name>.so (the
#   loader finds a plugin named <name> there) against sortcell::interfaces.
function(sortcell_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/sortcell/plugins")
  endif()
  set(target sortcell_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME sortcell_${name}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}"
    INSTALL_RPATH "$ORIGIN/../..")
  target_link_libraries(${target} PRIVATE sortcell::interfaces ${ARG_LIBRARIES})
  if(TARGET sortcell_warnings)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:sortcell_warnings>)
  endif()
  if(COMMAND sortcell_install_plugin AND NOT ARG_NO_INSTALL)
    sortcell_install_plugin(${target})
  endif()
endfunction()

# sortcell_add_contract_test(<name> PLUGIN <plugin target> SOURCES ... [LIBRARIES ...] [ARGS ...])
#   A doctest executable that runs an interface's contract suite (see
#   interfaces/conformance/) against the real plugin library, registered with CTest.
#   The test finds the plugin through SORTCELL_TEST_PLUGIN (its full path).
function(sortcell_add_contract_test name)
  cmake_parse_arguments(ARG "" "PLUGIN" "SOURCES;LIBRARIES;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sortcell::conformance ${ARG_LIBRARIES})
  add_dependencies(${name} ${ARG_PLUGIN})
  target_compile_definitions(${name} PRIVATE
    SORTCELL_TEST_PLUGIN="$<TARGET_FILE:${ARG_PLUGIN}>")
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "contract")
endfunction()

# Installs an in-tree plugin beside the kernel (not defined for third parties,
# whose plugins go wherever their SORTCELL_PLUGIN_PATH points).
if(DEFINED SORTCELL_PLUGIN_SUBDIR AND PROJECT_NAME STREQUAL "sortcell")
  function(sortcell_install_plugin target)
    install(TARGETS ${target} LIBRARY DESTINATION ${SORTCELL_PLUGIN_SUBDIR})
  endfunction()
endif()
