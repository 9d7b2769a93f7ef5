# sortcell::perception: pre-processing, colour, views and evaluation shared by the recognisers.
add_library(sortcell_perception SHARED
  src/preprocess.cpp
  src/colour.cpp
  src/views.cpp
  src/evaluation.cpp
  src/point_index.cpp)
add_library(sortcell::perception ALIAS sortcell_perception)
target_include_directories(sortcell_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sortcell_perception
  PUBLIC sortcell::interfaces
  PRIVATE pcl_filters pcl_search pcl_segmentation pcl_kdtree nanoflann::nanoflann)
set_target_properties(sortcell_perception PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
sortcell_target_defaults(sortcell_perception)
install(TARGETS sortcell_perception LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/sortcell DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SORTCELL_BUILD_TESTS)
  add_executable(perception_tests
    tests/main.cpp
    tests/test_preprocess.cpp
    tests/test_colour.cpp
    tests/test_views.cpp
    tests/test_evaluation.cpp
    tests/test_point_index.cpp)
  target_link_libraries(perception_tests PRIVATE sortcell::perception doctest::doctest pcl_io)
  target_compile_definitions(perception_tests PRIVATE
    SORTCELL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  sortcell_target_defaults(perception_tests)
  add_test(NAME perception_tests COMMAND perception_tests)
  set_tests_properties(perception_tests PROPERTIES LABELS "unit")
endif()
