add_executable(sortcell
  main.cpp
  cli_support.cpp
  cmd_plugins.cpp
  cmd_config.cpp
  cmd_parse.cpp
  cmd_eval_commands.cpp
  cmd_model.cpp
  cmd_program.cpp
  cmd_run.cpp
  cmd_synth.cpp
  cmd_recognise.cpp
  cmd_eval.cpp
  cmd_listen.cpp
  cmd_say.cpp
  cmd_eval_speech.cpp
  cmd_calibrate.cpp
  recognition_support.cpp
  recognition_image.cpp)
target_link_libraries(sortcell PRIVATE sortcell_kernel CLI11::CLI11)
target_link_libraries(sortcell PRIVATE sortcell_perception sortcell_scene sortcell_render)
target_link_libraries(sortcell PRIVATE sortcell_program sortcell_understanding)
target_link_libraries(sortcell PRIVATE sortcell_understanding)  # parse, eval-commands
target_link_libraries(sortcell PRIVATE sortcell_calibration)  # calibrate
sortcell_target_defaults(sortcell)
install(TARGETS sortcell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
