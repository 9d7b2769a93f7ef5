# Recogniser `fpfh`: a thin plugin over sortcell::localfeatures.
sortcell_add_plugin(fpfh SOURCES fpfh.cpp LIBRARIES sortcell::localfeatures)

if(SORTCELL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
