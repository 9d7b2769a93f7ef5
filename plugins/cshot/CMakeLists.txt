# Recogniser `cshot`: a thin plugin over sortcell::localfeatures.
sortcell_add_plugin(cshot SOURCES cshot.cpp LIBRARIES sortcell::localfeatures)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
