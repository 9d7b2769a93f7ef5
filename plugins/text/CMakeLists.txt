# SpeechIO `text`: typed turns (stdin or a script), robot words on stdout.
sortcell_add_plugin(text SOURCES src/text_plugin.cpp)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
