# sortcell::program: intention interpretation (rules + map -> passing points)
# and the executor (execution matrix -> JointBus).
add_library(sortcell_program SHARED src/intention.cpp src/executor.cpp src/safety.cpp
  src/stop_signal.cpp)
add_library(sortcell::program ALIAS sortcell_program)
set_target_properties(sortcell_program PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME program)
target_include_directories(sortcell_program PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_program PUBLIC sortcell::interfaces sortcell::kinematics
  PRIVATE sortcell::canopen)  # the bus capabilities (sortcell/bus/*.hpp)
sortcell_target_defaults(sortcell_program)
install(TARGETS sortcell_program LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_executable(test_program tests/test_main.cpp tests/test_intention.cpp tests/test_executor.cpp
    tests/test_safety.cpp tests/test_stop.cpp)
  target_link_libraries(test_program PRIVATE sortcell_program doctest::doctest)
  target_compile_definitions(test_program PRIVATE
    SORTCELL_ARM_URDF="${PROJECT_SOURCE_DIR}/configs/arm/sortcell_arm.urdf"
    # The simulator JointBus (plugins/simulator), when it is built: the executor runs on it.
    SORTCELL_SIMULATOR_PLUGIN="${CMAKE_BINARY_DIR}/${SORTCELL_PLUGIN_SUBDIR}/libsortcell_simulator.so")
  sortcell_target_defaults(test_program)
  add_test(NAME program.unit COMMAND test_program)
  set_tests_properties(program.unit PROPERTIES LABELS unit)
endif()

# End to end through the CLI (needs the sortcell executable and the topic-tree,
# robot-language and simulator plugins built).
if(SORTCELL_BUILD_TESTS)
  add_test(NAME program.cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/program_cli.sh $<TARGET_FILE:sortcell> ${PROJECT_SOURCE_DIR})
  set_tests_properties(program.cli PROPERTIES LABELS "unit")
endif()
