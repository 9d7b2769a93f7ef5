# sortcell::canopen: the CANopen CiA 301 / CiA 402 codec, replaceable CAN
# transports (SocketCAN, socketpair, candump logging), simulated CiA 402 drives,
# and the fault-injection list both joint buses read.
add_library(sortcell_canopen SHARED
  src/cia402.cpp
  src/emergency.cpp
  src/fault_injection.cpp
  src/protocol.cpp
  src/simulated_drive.cpp
  src/transport.cpp
  src/transport_registry.cpp)
add_library(sortcell::canopen ALIAS sortcell_canopen)
set_target_properties(sortcell_canopen PROPERTIES
  OUTPUT_NAME sortcell_canopen
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME canopen)
target_include_directories(sortcell_canopen PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_canopen PUBLIC sortcell::interfaces)
sortcell_target_defaults(sortcell_canopen)
install(TARGETS sortcell_canopen LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Simulated drives on a real CAN interface (vcan0), to try the socketcan bus without hardware.
add_executable(sortcell-drive-sim tools/drive_sim.cpp)
target_link_libraries(sortcell-drive-sim PRIVATE sortcell_canopen)
sortcell_target_defaults(sortcell-drive-sim)
install(TARGETS sortcell-drive-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(SORTCELL_BUILD_TESTS)
  add_executable(test_canopen
    tests/main.cpp
    tests/test_protocol.cpp
    tests/test_cia402.cpp
    tests/test_simulated_drive.cpp
    tests/test_transport.cpp)
  target_link_libraries(test_canopen PRIVATE sortcell::canopen doctest::doctest)
  sortcell_target_defaults(test_canopen)
  add_test(NAME canopen.unit COMMAND test_canopen)
  set_tests_properties(canopen.unit PROPERTIES LABELS "unit")
  # Without the interface (or without SocketCAN) it must say so and exit 1.
  add_test(NAME canopen.drive_sim_no_interface COMMAND sortcell-drive-sim --interface scnone0)
  set_tests_properties(canopen.drive_sim_no_interface PROPERTIES LABELS "unit"
    PASS_REGULAR_EXPRESSION "error: cannot open CAN interface|error: CAN interface 'scnone0' not found")
endif()
