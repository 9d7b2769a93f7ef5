# SceneSource `openni2`: a live RGB-D sensor through PCL's OpenNI2 grabber (Debian's PCL has it).
find_path(SORTCELL_OPENNI2_GRABBER pcl/io/openni2_grabber.h PATHS ${PCL_INCLUDE_DIRS} NO_DEFAULT_PATH)
if(NOT SORTCELL_OPENNI2_GRABBER)
  message(STATUS "openni2 plugin skipped: PCL was built without the OpenNI2 grabber")
  return()
endif()
sortcell_add_plugin(openni2 SOURCES openni2_source.cpp LIBRARIES sortcell::scene pcl_io)

if(SORTCELL_BUILD_TESTS)
  sortcell_add_contract_test(openni2.contract PLUGIN sortcell_plugin_openni2
    SOURCES tests/test_openni2_source.cpp)
  sortcell_target_defaults(openni2.contract)
  set_tests_properties(openni2.contract PROPERTIES LABELS "unit")
endif()
