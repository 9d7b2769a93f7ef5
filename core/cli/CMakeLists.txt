add_executable(sortcell
  main.cpp
  cli_support.cpp
  cmd_plugins.cpp
  cmd_config.cpp)
target_link_libraries(sortcell PRIVATE sortcell_kernel CLI11::CLI11)
sortcell_target_defaults(sortcell)
install(TARGETS sortcell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
